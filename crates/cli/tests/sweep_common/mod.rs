//! Test helpers: a fake `colony` executable (a shell script) and a driver for the `colony-sweep` binary.
#![allow(dead_code)]

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The fake colony (tests/fake-colony.sh, also used by scripts/ci-sweep.sh). `run` copies the config into the three outputs (so outputs are a pure function of the
/// config, as real runs are of config + seed) and `analyze` derives a summary from `aspect_ratio` and `seed`.
/// Knobs (environment): FAKE_CALLS (file: one line per invocation), FAKE_PIDS (file: pids of the script and
/// of its `sleep` child), FAKE_ENV (file: the RAYON_NUM_THREADS each run saw), FAKE_SLEEP (seconds `run` sleeps in a child process), FAKE_FAIL_SEED (seed whose
/// run exits 1), FAKE_NO_LINEAGE (run exits 0 without writing lineage.csv).
pub const FAKE_COLONY: &str = include_str!("../fake-colony.sh");

/// A temporary sweep workspace.
pub struct Sandbox {
    pub dir: tempfile::TempDir,
    pub colony: PathBuf,
    pub calls: PathBuf,
    pub pids: PathBuf,
}

impl Sandbox {
    pub fn new() -> Sandbox {
        let dir = tempfile::tempdir().unwrap();
        let colony = dir.path().join("fake-colony");
        write_exec(&colony, FAKE_COLONY);
        let calls = dir.path().join("calls.txt");
        let pids = dir.path().join("pids.txt");
        Sandbox { dir, colony, calls, pids }
    }

    pub fn path(&self) -> &Path {
        self.dir.path()
    }

    /// Writes a manifest `name.toml` with the given axes and returns its path. Output root: `<name>-out`.
    pub fn manifest(&self, name: &str, extra: &str) -> PathBuf {
        let p = self.path().join(format!("{name}.toml"));
        std::fs::write(&p, format!("out = \"{name}-out\"\n{extra}")).unwrap();
        p
    }

    /// The `colony-sweep` command with the fake colony and the call log wired in.
    pub fn sweep(&self) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_colony-sweep"));
        c.arg("--colony-exe").arg(&self.colony).env("FAKE_CALLS", &self.calls).env("FAKE_PIDS", &self.pids);
        c.current_dir(self.path());
        c
    }

    pub fn run(&self, args: &[&str]) -> Output {
        self.sweep().args(args).output().unwrap()
    }

    /// Lines of the call log (empty if none).
    pub fn calls(&self) -> Vec<String> {
        std::fs::read_to_string(&self.calls).unwrap_or_default().lines().map(str::to_string).collect()
    }

    pub fn clear_calls(&self) {
        let _ = std::fs::remove_file(&self.calls);
    }
}

pub fn write_exec(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap();
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

pub fn text(o: &Output) -> String {
    format!("stdout:\n{}\nstderr:\n{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// The standard test manifest body: 2 aspect ratios × 2 seeds (+ optional more), analysis on.
pub const AXES_2X2: &str =
    "analyze = true\n[base]\nmax_cells = 50\n[axes]\naspect_ratio = [2.0, 10.0]\nseed = [1, 2]\n";

/// Contents (lossy UTF-8) of every file under `dir`, by relative path (for comparing output trees).
pub fn tree(dir: &Path) -> std::collections::BTreeMap<String, String> {
    let mut out = std::collections::BTreeMap::new();
    fn walk(base: &Path, d: &Path, out: &mut std::collections::BTreeMap<String, String>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(base, &p, out);
            } else {
                out.insert(
                    p.strip_prefix(base).unwrap().display().to_string(),
                    String::from_utf8_lossy(&std::fs::read(&p).unwrap()).into_owned(),
                );
            }
        }
    }
    walk(dir, dir, &mut out);
    out
}
