//! The study scripts' measures against synthetic inputs whose answer is known (scripts/tests/, pytest in the test
//! venv that scripts/test.sh sets up): the front speed and the log-spiral slope of a mutant sector that
//! scripts/range-expansion.py fits and scripts/huygens-table.py compares with the Huygens construction; the
//! collectors' mean ± s.e. and Wilson interval (scripts/sweep_tables.py) against scipy; the broken-stick fit of
//! τ̄(a) (scripts/fits.py) on data of a known onset; the Huygens fronts' CSV round trip (scripts/huygens_fronts.py) and
//! the binned mean of scripts/plot-huygens.py; the collectors (scripts/range-mixed-collect.py, genetics-collect.py)
//! over a study collected from two machines.
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn python() -> PathBuf {
    std::env::var("COLONY_TEST_PYTHON").map(PathBuf::from).unwrap_or_else(|_| root().join(".venv-test/bin/python"))
}

#[test]
fn the_study_scripts_recover_known_answers() {
    let tmp = tempfile::tempdir().unwrap();
    let tests = root().join("scripts/tests");
    let out = Command::new(python())
        .current_dir(tmp.path())
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg(&tests)
        .output()
        .unwrap_or_else(|e| {
            panic!("{}: {e} (run scripts/setup-python.sh, or set COLONY_TEST_PYTHON)", python().display())
        });
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "pytest scripts/tests:\n{text}");
    // every script test ran: none skipped for a missing package, none deselected
    assert!(text.contains(" passed") && !text.contains("skipped") && !text.contains("deselected"), "{text}");
}
