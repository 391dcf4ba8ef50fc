//! The one mapping from how a command ended to the process exit code: 0 success, 1 a failure
//! while working, 2 bad input (the user's to fix). Commands return `Ok(code)` for an outcome
//! (a figure panel or a sweep task that failed: 1; an interrupted sweep: 128 + signal) and
//! `Err` for an error; [`exit_code`] and [`message`] decide for every error, knowing each
//! library's typed error.

use colony_analysis::AnalyzeError;
use colony_figures::FiguresError;
use colony_sweep::SweepError;

/// Exit code of a failure while working.
pub const FAILURE: u8 = 1;
/// Exit code of bad input.
pub const BAD_INPUT: u8 = 2;

/// An error that is the user's input, not a failure: exit code 2.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// True when `err` is bad input: a [`UsageError`], or a library error that says so.
pub fn is_bad_input(err: &anyhow::Error) -> bool {
    if err.is::<UsageError>() {
        true
    } else if let Some(e) = err.downcast_ref::<AnalyzeError>() {
        e.is_bad_input()
    } else if let Some(e) = err.downcast_ref::<FiguresError>() {
        e.is_bad_input()
    } else if let Some(e) = err.downcast_ref::<SweepError>() {
        e.is_bad_input()
    } else {
        false
    }
}

/// The exit code of `err`: 2 for bad input, 1 for any other failure.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    if is_bad_input(err) {
        BAD_INPUT
    } else {
        FAILURE
    }
}

/// What is printed after `error: `. Bad input, and every figure or sweep error, prints its own
/// message (it names the file, flag or field); other failures print with their causes, each
/// once: a cause whose text the message already holds (an error type that prints its source
/// and also returns it as its `source()`, as an OS error often is) is not repeated.
pub fn message(err: &anyhow::Error) -> String {
    if is_bad_input(err) || err.is::<FiguresError>() || err.is::<SweepError>() {
        return err.to_string();
    }
    let mut text = err.to_string();
    for cause in err.chain().skip(1) {
        let c = cause.to_string();
        if !text.contains(&c) {
            text = format!("{text}: {c}");
        }
    }
    text
}

/// The exit code of an argument error of clap: 0 for `--help` and `--version`, else 2.
pub fn clap_exit_code(err: &clap::Error) -> u8 {
    if err.use_stderr() {
        BAD_INPUT
    } else {
        0
    }
}

/// The exit code of a command's outcome code (a sweep's 0, 1 or 128 + signal), as a process
/// exit status (0..=255).
pub fn outcome_code(code: i32) -> u8 {
    code.clamp(0, 255) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_library_error_maps_to_its_class() {
        let usage = anyhow::Error::new(UsageError("--x: bad".into()));
        assert_eq!((exit_code(&usage), message(&usage)), (2, "--x: bad".to_string()));
        let bad = anyhow::Error::new(AnalyzeError::Input("a.csv: no rods".into()));
        assert_eq!((exit_code(&bad), message(&bad)), (2, "a.csv: no rods".to_string()));
        let io = || std::io::Error::new(std::io::ErrorKind::NotFound, "gone");
        let write = anyhow::Error::new(AnalyzeError::Write { path: "o".into(), source: io() });
        // analysis failures print their causes, each once (issue 17: "cannot write: X: X")
        assert_eq!((exit_code(&write), message(&write)), (1, "o: cannot write: gone".to_string()));
        let chained = anyhow::Error::new(AnalyzeError::Write { path: "o".into(), source: io() }).context("saving");
        assert_eq!(message(&chained), "saving: o: cannot write: gone");
        let fig = anyhow::Error::new(FiguresError::Io { path: "f.png".into(), source: io() });
        assert_eq!((exit_code(&fig), message(&fig)), (1, "f.png: gone".to_string()));
        let fig = anyhow::Error::new(FiguresError::Usage("--panels: no".into()));
        assert_eq!(exit_code(&fig), 2);
        let sweep = anyhow::Error::new(SweepError::Spawn { program: "colony".into(), source: io() });
        assert_eq!((exit_code(&sweep), message(&sweep)), (2, "cannot run `colony`: gone".to_string()));
        let other = anyhow::Error::new(io()).context("reading x");
        assert_eq!((exit_code(&other), message(&other)), (1, "reading x: gone".to_string()));
        assert_eq!(outcome_code(130), 130);
        assert_eq!(outcome_code(-1), 0);
    }
}
