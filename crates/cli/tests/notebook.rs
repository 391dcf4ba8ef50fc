//! examples/quickstart.ipynb runs top to bottom (issue 21, item 2): it grows a 2,000-rod colony with `colony.run`,
//! draws it by orientation, finds its defects and plots g_N(r) and τ̄(t) — executed here with nbclient in a
//! temporary directory, so the notebook cannot rot. scripts/test.sh installs the package, nbclient, ipykernel and
//! matplotlib into the test venv.
use std::path::{Path, PathBuf};
use std::process::Command;

#[test]
fn the_quickstart_notebook_executes_and_draws_its_four_figures() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let py =
        std::env::var("COLONY_TEST_PYTHON").map(PathBuf::from).unwrap_or_else(|_| root.join(".venv-test/bin/python"));
    let tmp = tempfile::tempdir().unwrap();
    let out = Command::new(&py)
        .arg(root.join("python/tests/execute_notebook.py"))
        .arg(root.join("examples/quickstart.ipynb"))
        .arg(tmp.path())
        .output()
        .unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(
        out.status.success(),
        "examples/quickstart.ipynb failed (needs `{} -m pip install ./python nbclient ipykernel matplotlib`):\n{text}",
        py.display()
    );
    assert!(text.contains("4 images"), "{text}");
    assert!(tmp.path().join("runs/quickstart/trajectory.gsd").is_file(), "the notebook's run is not where it says");
}
