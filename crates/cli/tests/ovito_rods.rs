//! Rods as rods in OVITO (issue 21, item 3): a colony run of a horizontal and a vertical rod, rendered by PyPI
//! `ovito` with its Tachyon renderer through `colony.ovito.rods_modifier` (python/colony/ovito.py), must show each
//! rod ten times longer along its own axis than across it, in different colours
//! (python/tests/ovito_render_check.py). OVITO and the Vulkan driver it links against are installed by
//! scripts/setup-ovito.sh; the test skips, saying why, only where that driver cannot be installed.
use std::path::Path;
use std::process::Command;

#[test]
fn ovito_draws_colony_rods_as_spherocylinders_of_their_length() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let setup = Command::new("bash").arg(root.join("scripts/setup-ovito.sh")).output().unwrap();
    let log = String::from_utf8_lossy(&setup.stderr);
    if setup.status.code() == Some(3) {
        eprintln!("SKIPPED ovito_draws_colony_rods_as_spherocylinders_of_their_length: {}", log.trim());
        return;
    }
    assert!(setup.status.success(), "scripts/setup-ovito.sh failed:\n{log}");
    let python = String::from_utf8(setup.stdout).unwrap().lines().last().unwrap().trim().to_string();

    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("rods.csv");
    std::fs::write(&csv, "x,y,theta,length\n-1.0,0,0,1.0\n1.0,0,1.5707963,1.0\n").unwrap();
    let run = tmp.path().join("run");
    let colony = Command::new(env!("CARGO_BIN_EXE_colony"))
        .args(["run", "--initial"])
        .arg(&csv)
        .args(["--aspect-ratio", "10", "--max-time", "0.001", "--frame-interval", "0.001", "--quiet", "--out"])
        .arg(&run)
        .output()
        .unwrap();
    assert!(colony.status.success(), "colony run: {}", String::from_utf8_lossy(&colony.stderr));

    let check = Command::new(&python)
        .arg(root.join("python/tests/ovito_render_check.py"))
        .arg(&run)
        .arg(tmp.path().join("rods.png"))
        .output()
        .unwrap();
    let out = format!("{}{}", String::from_utf8_lossy(&check.stdout), String::from_utf8_lossy(&check.stderr));
    assert!(check.status.success(), "the OVITO rendering check failed:\n{out}");
    assert!(out.contains("horizontal rod:") && out.trim_end().ends_with("ok"), "{out}");
}
