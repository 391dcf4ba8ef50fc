//! Positioned file I/O used by the writer and the repair code. Every mutating operation goes
//! through here so that tests can inject a crash at any of them (`cfg(test)` only).

use std::fs::File;
use std::path::{Path, PathBuf};

#[cfg(test)]
use crate::error::GsdError;
use crate::error::{io_err, Result};

/// Read exactly `buf.len()` bytes at `offset` (pread; does not move a shared cursor).
pub(crate) fn read_at(file: &File, path: &Path, buf: &mut [u8], offset: u64) -> Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileExt;
        file.read_exact_at(buf, offset).map_err(io_err(path, "reading"))
    }
    #[cfg(windows)]
    {
        use std::os::windows::fs::FileExt;
        let mut done = 0;
        while done < buf.len() {
            let k = file.seek_read(&mut buf[done..], offset + done as u64).map_err(io_err(path, "reading"))?;
            if k == 0 {
                return Err(io_err(path, "reading")(std::io::ErrorKind::UnexpectedEof.into()));
            }
            done += k;
        }
        Ok(())
    }
}

fn write_at(file: &File, path: &Path, buf: &[u8], offset: u64) -> Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileExt;
        file.write_all_at(buf, offset).map_err(io_err(path, "writing"))
    }
    #[cfg(windows)]
    {
        use std::os::windows::fs::FileExt;
        let mut done = 0;
        while done < buf.len() {
            done += file.seek_write(&buf[done..], offset + done as u64).map_err(io_err(path, "writing"))?;
        }
        Ok(())
    }
}

/// Simulated crash for tests: after `ops_left` more operations, the next one fails; a write
/// longer than 8 bytes that is not the header is then torn (its first half is written).
#[cfg(test)]
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fault {
    pub ops_left: u64,
    pub tear: bool,
}

/// A file opened for writing, with the crash-injection hook.
#[derive(Debug)]
pub(crate) struct RawFile {
    pub file: File,
    pub path: PathBuf,
    #[cfg(test)]
    pub fault: Option<Fault>,
    /// Tests that inject crashes skip the real fsync (its effect cannot be observed without a
    /// power cut, and it is slow); the call is still counted as an operation.
    #[cfg(test)]
    pub skip_sync: bool,
    /// Skip every `sync` (counted all the same): for a file nobody can see yet, which its owner
    /// syncs once, whole, before publishing it (a rebuilt trajectory, [`crate::truncate_frames`]).
    pub defer_sync: bool,
}

impl RawFile {
    pub fn new(file: File, path: &Path) -> RawFile {
        RawFile {
            file,
            path: path.to_path_buf(),
            #[cfg(test)]
            fault: None,
            #[cfg(test)]
            skip_sync: false,
            defer_sync: false,
        }
    }

    /// Count an operation; `Err` when the injected crash happens now. Returns how many bytes of
    /// a write of `len` bytes at `offset` to perform before failing.
    #[cfg(test)]
    fn crash_point(&mut self, len: usize, offset: u64) -> std::result::Result<(), usize> {
        if let Some(f) = &mut self.fault {
            if f.ops_left == 0 {
                let torn = if f.tear && len > 8 && offset != 0 { len / 2 } else { 0 };
                return Err(torn);
            }
            f.ops_left -= 1;
        }
        Ok(())
    }

    #[cfg(test)]
    fn injected(&self) -> GsdError {
        GsdError::Io {
            path: self.path.clone(),
            op: "writing (injected crash)",
            source: std::io::Error::other("injected crash"),
        }
    }

    pub fn pwrite(&mut self, offset: u64, buf: &[u8]) -> Result<()> {
        #[cfg(test)]
        if let Err(torn) = self.crash_point(buf.len(), offset) {
            if torn > 0 {
                write_at(&self.file, &self.path, &buf[..torn], offset)?;
            }
            return Err(self.injected());
        }
        write_at(&self.file, &self.path, buf, offset)
    }

    pub fn pread(&self, offset: u64, buf: &mut [u8]) -> Result<()> {
        read_at(&self.file, &self.path, buf, offset)
    }

    /// `sync_data`: data reaches the disk before anything written after this call.
    pub fn sync(&mut self) -> Result<()> {
        #[cfg(test)]
        {
            if self.crash_point(0, 0).is_err() {
                return Err(self.injected());
            }
            if self.skip_sync {
                return Ok(());
            }
        }
        if self.defer_sync {
            return Ok(());
        }
        self.file.sync_data().map_err(io_err(&self.path, "syncing"))
    }

    pub fn set_len(&mut self, len: u64) -> Result<()> {
        #[cfg(test)]
        if self.crash_point(0, 0).is_err() {
            return Err(self.injected());
        }
        self.file.set_len(len).map_err(io_err(&self.path, "truncating"))
    }

    pub fn len(&self) -> Result<u64> {
        Ok(self.file.metadata().map_err(io_err(&self.path, "reading metadata of"))?.len())
    }
}
