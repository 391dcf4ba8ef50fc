//! The Python package (python/, issue 21) against the command line: `colony.open` reads a run's frames, times,
//! lineage and parameters as its files have them, and `colony.analysis.defects` gives the numbers of
//! `colony analyze defects --json` bit for bit (python/tests/package_check.py). scripts/test.sh installs the
//! package into the test venv (`python -m pip install ./python`) before the suite runs.
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The test venv's interpreter (COLONY_TEST_PYTHON, else .venv-test/bin/python).
fn python() -> PathBuf {
    std::env::var("COLONY_TEST_PYTHON").map(PathBuf::from).unwrap_or_else(|_| root().join(".venv-test/bin/python"))
}

/// Run the test venv's Python with `args` in `cwd` (outside the repository, so `import colony` is the installed
/// package, not python/colony); its stdout and stderr, and whether it succeeded.
fn run_python(cwd: &Path, args: &[&std::ffi::OsStr]) -> (bool, String) {
    let out = Command::new(python()).current_dir(cwd).args(args).output().unwrap();
    (out.status.success(), format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr)))
}

#[test]
fn the_python_package_reads_runs_and_finds_defects_as_the_command_line_does() {
    let py = python();
    let probe = Command::new(&py).args(["-c", "import colony._colony"]).output();
    assert!(
        matches!(&probe, Ok(o) if o.status.success()),
        "the colony Python package is not installed in {}: run `{} -m pip install ./python` (scripts/test.sh does)",
        py.display(),
        py.display()
    );
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    let out = Command::new(env!("CARGO_BIN_EXE_colony"))
        .args(["run", "-q", "--max-cells", "2000", "--frame-interval", "0.1", "--out"])
        .arg(&run)
        .output()
        .unwrap();
    assert!(out.status.success(), "colony run: {}", String::from_utf8_lossy(&out.stderr));
    let script = root().join("python/tests/package_check.py");
    let (ok, text) = run_python(
        tmp.path(),
        &[script.as_os_str(), run.as_os_str(), env!("CARGO_BIN_EXE_colony").as_ref(), tmp.path().as_os_str()],
    );
    assert!(ok, "python/tests/package_check.py:\n{text}");
    assert!(text.starts_with("ok:"), "{text}");
}

/// The package against answers known in closed form (python/tests/test_analytic.py, pytest): aligned rods have
/// S = g_N = 1, a director winding by ±1/2 one defect of that charge at its centre, a uniform velocity no vorticity,
/// two half-planes the H0 of one straight interface.
#[test]
fn the_python_package_gives_the_analytic_answers() {
    let tmp = tempfile::tempdir().unwrap();
    let tests = root().join("python/tests/test_analytic.py");
    let args = [
        "-m".as_ref(),
        "pytest".as_ref(),
        "-q".as_ref(),
        "-p".as_ref(),
        "no:cacheprovider".as_ref(),
        tests.as_os_str(),
    ];
    let (ok, text) = run_python(tmp.path(), &args);
    assert!(ok, "pytest python/tests/test_analytic.py (needs the package and pytest):\n{text}");
    assert!(text.contains("7 passed"), "{text}");
}

/// Issue 19: two neutral strains assigned at N0 = 100 give the H0 of the allele analysis's own ensemble, within
/// the seed-to-seed error (python/tests/strains_vs_alleles.py: 8 colonies to 1,000 rods, paired over colonies).
#[test]
fn neutral_strains_have_the_heterozygosity_of_the_allele_analysis() {
    let tmp = tempfile::tempdir().unwrap();
    let script = root().join("python/tests/strains_vs_alleles.py");
    let (ok, text) =
        run_python(tmp.path(), &[script.as_os_str(), env!("CARGO_BIN_EXE_colony").as_ref(), tmp.path().as_os_str()]);
    assert!(ok, "python/tests/strains_vs_alleles.py:\n{text}");
    assert!(text.trim_end().ends_with("ok"), "{text}");
}
