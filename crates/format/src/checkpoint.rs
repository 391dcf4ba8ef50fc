//! The envelope of `checkpoint.bin`: the engine's state is opaque bytes here; the envelope
//! says which format they are in, which parameter table they belong to, and whether they
//! arrived intact.
//!
//! ```text
//! "COLONYCK"        8 bytes, magic
//! version           u32 LE  (7; 6 held a body without the cells' sleep states and the active-set
//!                           parameters, 5 held a body without the nutrient field and the cells' growth factors,
//!                           4 a parameter table without walls and lineage records without removal,
//!                           3 a body without strains, 2 and earlier had no parameter hash and no checksum)
//! params_hash       u64 LE  FNV-1a of the parameters' JSON (run_json::params_hash)
//! body length       u64 LE
//! body              the engine's state (bincode)
//! checksum          u64 LE  FNV-1a of every byte before it
//! ```

use crate::fsutil::{fnv1a, write_atomic};
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"COLONYCK";
/// The envelope version this build writes and reads. The body is the engine's bincode, which is
/// not self-describing, so a change of the engine's state (4: every cell's strain and the strain
/// table, 2026-12-23; 5: the wall table in the parameters, each lineage record's removal and the
/// outflow box, 2026-12-23; 6: the nutrient field and every cell's growth factor, 2026-12-23; 7: every cell's sleep state
/// and the `[active_set]` parameters, 2026-12-24) bumps
/// it: an older checkpoint is then refused with its version named rather than misread.
pub const CHECKPOINT_FORMAT: u32 = 7;
const HEAD: usize = 8 + 4 + 8 + 8;

/// A checkpoint's verified contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckpointEnvelope {
    /// Hex FNV-1a of the parameter table the body was written with.
    pub params_hash: String,
    pub body: Vec<u8>,
}

#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("cannot read checkpoint {}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{} is not a colony checkpoint: {what}", path.display())]
    Corrupt { path: PathBuf, what: String },
    #[error(
        "{}: checkpoint format {found} (this colony reads format {CHECKPOINT_FORMAT}); it was written by {}; \
         resume it with the colony that wrote it, or start the run again",
        path.display(),
        written_by(*found)
    )]
    Version { path: PathBuf, found: u32 },
}

/// Which colony wrote a checkpoint of format `found` (for the error message).
fn written_by(found: u32) -> &'static str {
    match found {
        0..=2 => "an older colony (before the run-format crate, 2026-12-20)",
        3 => "an older colony (before strains, 2026-12-23)",
        5 => "an older colony (before the nutrient field, 2026-12-23)",
        4 => "an older colony (before walls and cell removal, 2026-12-23)",
        6 => "an older colony (before the active set, 2026-12-24)",
        f if f < CHECKPOINT_FORMAT => "an older colony",
        _ => "a newer colony",
    }
}

/// Writes the checkpoint atomically (temporary file, sync, rename).
pub fn save(path: &Path, params_hash: &str, body: &[u8]) -> std::io::Result<()> {
    let hash = u64::from_str_radix(params_hash, 16).map_err(|_| std::io::Error::other("parameter hash is not hex"))?;
    let mut bytes = Vec::with_capacity(HEAD + body.len() + 8);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&CHECKPOINT_FORMAT.to_le_bytes());
    bytes.extend_from_slice(&hash.to_le_bytes());
    bytes.extend_from_slice(&(body.len() as u64).to_le_bytes());
    bytes.extend_from_slice(body);
    let sum = fnv1a(&bytes);
    bytes.extend_from_slice(&sum.to_le_bytes());
    write_atomic(path, |w| w.write_all(&bytes))
}

/// Reads and verifies a checkpoint: magic, version, length and checksum.
pub fn load(path: &Path) -> Result<CheckpointEnvelope, CheckpointError> {
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io { path: path.into(), source })?;
    let corrupt = |what: &str| CheckpointError::Corrupt { path: path.into(), what: what.into() };
    if bytes.len() < 12 || &bytes[..8] != MAGIC {
        return Err(corrupt("bad magic"));
    }
    let u64_at = |k: usize| u64::from_le_bytes(bytes[k..k + 8].try_into().expect("8 bytes"));
    let found = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if found != CHECKPOINT_FORMAT {
        return Err(CheckpointError::Version { path: path.into(), found });
    }
    if bytes.len() < HEAD + 8 {
        return Err(corrupt("truncated header"));
    }
    let len = u64_at(20);
    if len != (bytes.len() - HEAD - 8) as u64 {
        return Err(corrupt(&format!(
            "body of {len} bytes announced, {} present (truncated?)",
            bytes.len() - HEAD - 8
        )));
    }
    let end = bytes.len() - 8;
    if fnv1a(&bytes[..end]) != u64_at(end) {
        return Err(corrupt("checksum mismatch (the file was altered or damaged)"));
    }
    Ok(CheckpointEnvelope { params_hash: format!("{:016x}", u64_at(12)), body: bytes[HEAD..end].to_vec() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_every_single_byte_flip_is_caught() {
        let t = tempfile::tempdir().unwrap();
        let p = t.path().join("checkpoint.bin");
        save(&p, "00000000deadbeef", b"state bytes").unwrap();
        let ck = load(&p).unwrap();
        assert_eq!(ck, CheckpointEnvelope { params_hash: "00000000deadbeef".into(), body: b"state bytes".to_vec() });
        let good = std::fs::read(&p).unwrap();
        for k in 0..good.len() {
            for bit in [0x01u8, 0x80] {
                let mut bad = good.clone();
                bad[k] ^= bit;
                std::fs::write(&p, &bad).unwrap();
                assert!(load(&p).is_err(), "flip of bit {bit:#x} in byte {k} was not caught");
            }
        }
        for cut in 0..good.len() {
            std::fs::write(&p, &good[..cut]).unwrap();
            assert!(load(&p).is_err(), "truncation to {cut} bytes was not caught");
        }
    }

    #[test]
    fn an_older_format_says_what_it_is_and_what_to_do() {
        let t = tempfile::tempdir().unwrap();
        let p = t.path().join("checkpoint.bin");
        let mut old = b"COLONYCK".to_vec();
        old.extend_from_slice(&2u32.to_le_bytes());
        old.extend_from_slice(&[0; 16]);
        std::fs::write(&p, &old).unwrap();
        let e = load(&p).unwrap_err().to_string();
        assert!(e.contains("format 2") && e.contains("older colony") && e.contains("start the run again"), "{e}");
        // format 3: the body before strains, which this build's bincode cannot read
        old[8..12].copy_from_slice(&3u32.to_le_bytes());
        std::fs::write(&p, &old).unwrap();
        let e = load(&p).unwrap_err().to_string();
        assert!(e.contains("format 3 (this colony reads format 7)") && e.contains("before strains"), "{e}");
        // format 5: the body before the nutrient field
        old[8..12].copy_from_slice(&5u32.to_le_bytes());
        std::fs::write(&p, &old).unwrap();
        let e = load(&p).unwrap_err().to_string();
        assert!(e.contains("format 5 (this colony reads format 7)") && e.contains("before the nutrient field"), "{e}");
        // format 4: the parameter table before walls, lineage records without removal
        old[8..12].copy_from_slice(&4u32.to_le_bytes());
        std::fs::write(&p, &old).unwrap();
        let e = load(&p).unwrap_err().to_string();
        assert!(e.contains("format 4 (this colony reads format 7)") && e.contains("before walls"), "{e}");
        // format 6: the body before the cells' sleep states
        old[8..12].copy_from_slice(&6u32.to_le_bytes());
        std::fs::write(&p, &old).unwrap();
        let e = load(&p).unwrap_err().to_string();
        assert!(e.contains("format 6 (this colony reads format 7)") && e.contains("before the active set"), "{e}");
    }
}
