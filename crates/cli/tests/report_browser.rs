//! The report in a real browser (issue 21, item 4): `colony report` of a small analysed run, opened in Debian's
//! headless Chromium driven by Playwright (python/tests/report_browser_check.py): every image decodes, nothing on
//! the console, no script error or failed request, a full-page screenshot taken. Chromium and Playwright are
//! installed by scripts/setup-browser.sh; the test skips, saying why, only where Chromium cannot be installed.
use std::path::Path;
use std::process::Command;

fn colony(args: &[&str], dir: &Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_colony")).args(args).arg(dir).output().unwrap();
    assert!(out.status.success(), "colony {args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn the_report_shows_in_headless_chromium_with_every_image_and_a_clean_console() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let setup = Command::new("bash").arg(root.join("scripts/setup-browser.sh")).output().unwrap();
    let log = String::from_utf8_lossy(&setup.stderr);
    if setup.status.code() == Some(3) {
        eprintln!("SKIPPED the_report_shows_in_headless_chromium: {}", log.trim());
        return;
    }
    assert!(setup.status.success(), "scripts/setup-browser.sh failed:\n{log}");
    let last = String::from_utf8(setup.stdout).unwrap().lines().last().unwrap().trim().to_string();
    let (python, chromium) = last.split_once(' ').expect("setup-browser.sh prints PYTHON CHROMIUM");

    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    colony(&["run", "-q", "--aspect-ratio", "5", "--max-cells", "150", "--frame-interval", "0.1", "--out"], &run);
    colony(&["analyze", "-q"], &run);
    colony(&["report"], &run);
    let check = Command::new(python)
        .arg(root.join("python/tests/report_browser_check.py"))
        .arg(run.join("report/index.html"))
        .arg(tmp.path().join("report.png"))
        .arg(chromium)
        .output()
        .unwrap();
    let out = format!("{}{}", String::from_utf8_lossy(&check.stdout), String::from_utf8_lossy(&check.stderr));
    assert!(check.status.success(), "the report in Chromium:\n{out}");
    assert!(out.contains("images decoded") && out.trim_end().ends_with("ok"), "{out}");
}
