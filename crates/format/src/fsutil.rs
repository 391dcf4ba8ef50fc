//! Replacing a file so that a reader, or a process killed at any moment, never sees it torn.

use std::io::Write;
use std::path::Path;

/// Writes `path` atomically: a temporary file in the same directory (named after the target
/// and this process, so two processes never share one), written by `write`, flushed and
/// synced, then renamed over the target, and the directory synced. A reader sees the old
/// file or the new one; on error the temporary file is removed and the target is untouched.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut w = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        write(&mut w)?;
        w.flush()?;
        w.get_ref().sync_all()?;
        drop(w);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
        return result;
    }
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// [`write_atomic`] of a byte string.
pub fn write_atomic_bytes(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// 64-bit FNV-1a (Fowler–Noll–Vo; offset basis 0xcbf29ce484222325, prime 0x100000001b3).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// [`fnv1a`] as 16 lowercase hex digits.
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a(bytes))
}

/// What a command had written under an output path before it ran, so that a command that
/// fails can take back what it added: every file and directory under `path` that was not
/// there before (and, when `path` itself did not exist, `path` and the parent directories
/// created for it). Files that existed before are left as they are.
///
/// Call [`NewOutputs::keep`] on success; dropping the guard without it (an error, a `?`)
/// removes the new outputs.
#[derive(Debug)]
pub struct NewOutputs {
    /// The topmost path that did not exist (removed whole), if any.
    created: Option<std::path::PathBuf>,
    /// `path` when it existed, with what it held then.
    existing: Option<(std::path::PathBuf, std::collections::HashSet<std::path::PathBuf>)>,
    armed: bool,
}

impl NewOutputs {
    /// Records the state of `path` (a file or a directory, existing or not).
    pub fn watch(path: &Path) -> Self {
        let mut g = NewOutputs { created: None, existing: None, armed: true };
        if path.symlink_metadata().is_ok() {
            let mut before = std::collections::HashSet::new();
            if path.is_dir() {
                walk(path, &mut |p| {
                    before.insert(p.to_path_buf());
                });
            }
            g.existing = Some((path.to_path_buf(), before));
        } else {
            // The highest missing ancestor: `create_dir_all` may make it.
            let mut top = path.to_path_buf();
            while let Some(parent) = top.parent().filter(|p| !p.as_os_str().is_empty()) {
                if parent.symlink_metadata().is_ok() {
                    break;
                }
                top = parent.to_path_buf();
            }
            g.created = Some(top);
        }
        g
    }
    /// The command succeeded: keep everything.
    pub fn keep(mut self) {
        self.armed = false;
    }
    /// Removes the new outputs now (what dropping the guard does).
    pub fn remove(mut self) {
        self.undo();
    }
    fn undo(&mut self) {
        if !std::mem::take(&mut self.armed) {
            return;
        }
        if let Some(top) = &self.created {
            if top.is_dir() {
                let _ = std::fs::remove_dir_all(top);
            } else {
                let _ = std::fs::remove_file(top);
            }
        }
        if let Some((root, before)) = &self.existing {
            let mut added = Vec::new();
            if root.is_dir() {
                walk(root, &mut |p| {
                    if !before.contains(p) {
                        added.push(p.to_path_buf());
                    }
                });
            }
            // Deepest first, so directories are empty when their turn comes.
            added.sort_by_key(|p| std::cmp::Reverse(p.components().count()));
            for p in added {
                if p.symlink_metadata().is_ok_and(|m| m.is_dir()) {
                    let _ = std::fs::remove_dir_all(&p);
                } else {
                    let _ = std::fs::remove_file(&p);
                }
            }
        }
    }
}

impl Drop for NewOutputs {
    fn drop(&mut self) {
        self.undo();
    }
}

/// Calls `f` on every entry under `dir` (not following symbolic links).
fn walk(dir: &Path, f: &mut dyn FnMut(&Path)) {
    let Ok(rd) = std::fs::read_dir(dir) else { return };
    for e in rd.flatten() {
        let p = e.path();
        f(&p);
        if e.file_type().is_ok_and(|t| t.is_dir()) {
            walk(&p, f);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_published_test_vectors() {
        // http://www.isthe.com/chongo/src/fnv/test_fnv.c (FNV-1a 64)
        assert_eq!(fnv1a(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn replaces_whole_and_leaves_nothing_on_error() {
        let t = tempfile::tempdir().unwrap();
        let p = t.path().join("f.txt");
        write_atomic_bytes(&p, b"one").unwrap();
        write_atomic_bytes(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let e = write_atomic(&p, |_| Err(std::io::Error::other("disk full")));
        assert!(e.is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(t.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, vec![std::ffi::OsString::from("f.txt")]);
    }

    #[test]
    fn new_outputs_are_taken_back_unless_kept() {
        let t = tempfile::tempdir().unwrap();
        // a missing directory (two levels): removed whole
        let out = t.path().join("a").join("b");
        let g = NewOutputs::watch(&out);
        std::fs::create_dir_all(out.join("grids")).unwrap();
        std::fs::write(out.join("grids").join("x.npy"), b"x").unwrap();
        drop(g);
        assert!(!t.path().join("a").exists());
        // an existing directory: only what was added goes
        let out = t.path().join("c");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("old.csv"), b"old").unwrap();
        let g = NewOutputs::watch(&out);
        std::fs::write(out.join("old.csv"), b"new").unwrap();
        std::fs::create_dir_all(out.join("grids/frame_0")).unwrap();
        std::fs::write(out.join("grids/frame_0/S.npy"), b"x").unwrap();
        std::fs::write(out.join("new.csv"), b"x").unwrap();
        g.remove();
        let names: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, vec![std::ffi::OsString::from("old.csv")]);
        // kept
        let out = t.path().join("d.gif");
        let g = NewOutputs::watch(&out);
        std::fs::write(&out, b"gif").unwrap();
        g.keep();
        assert!(out.exists());
    }
}
