//! Small file-system helpers: atomic writes and a content hash.

use crate::error::SweepError;
use std::path::Path;

/// Writes `bytes` to `path` atomically: to a temporary file in the same directory, flushed to disk,
/// then renamed over `path`.
///
/// Behaviour: `rename(2)` within one file system is atomic, so a reader (or a re-run after a crash or
/// SIGKILL) sees either the old file, or no file, or the complete new one, never a partial one. This is
/// what makes a completion marker trustworthy.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SweepError> {
    colony_format::fsutil::write_atomic_bytes(path, bytes).map_err(|e| SweepError::io("writing", path, e))
}

/// Reads a whole file as UTF-8 text, with the path in the error.
pub fn read_text(path: &Path) -> Result<String, SweepError> {
    std::fs::read_to_string(path).map_err(|e| SweepError::io("reading", path, e))
}

/// Creates a directory and its parents, with the path in the error.
pub fn create_dir_all(path: &Path) -> Result<(), SweepError> {
    std::fs::create_dir_all(path).map_err(|e| SweepError::io("creating directory", path, e))
}

/// 64-bit FNV-1a hash (Fowler–Noll–Vo; offset basis 0xcbf29ce484222325, prime 0x100000001b3),
/// as lowercase hex. Used to tie a completion marker to the exact config text it was produced from.
///
/// # Example
/// ```
/// assert_eq!(colony_sweep::fnv1a_hex(b"a"), "af63dc4c8601ec8c");
/// ```
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    colony_format::fsutil::fnv1a_hex(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_published_test_vectors() {
        // Test vectors from the FNV reference (Landon Curt Noll's test suite).
        assert_eq!(fnv1a_hex(b""), "cbf29ce484222325");
        assert_eq!(fnv1a_hex(b"a"), "af63dc4c8601ec8c");
        assert_eq!(fnv1a_hex(b"foobar"), "85944171f73967e8");
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("done.json");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, vec![std::ffi::OsString::from("done.json")]);
    }

    #[test]
    fn atomic_write_into_missing_directory_is_an_io_error_naming_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("nope").join("x");
        let e = write_atomic(&p, b"x").unwrap_err();
        assert!(e.to_string().contains("nope"), "{e}");
    }
}
