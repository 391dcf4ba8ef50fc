//! Every example config the docs point to (docs/examples/*.toml) parses and validates, so a
//! command copied from the README or the docs does not start with a config error.

use colony_sim::params::Params;

#[test]
fn every_example_config_parses_and_validates() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&path).unwrap();
            let p = Params::from_toml_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            p.validate().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            checked += 1;
        }
    }
    assert!(checked >= 5, "{checked} example configs");
}
