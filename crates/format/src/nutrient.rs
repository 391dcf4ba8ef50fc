//! The nutrient field of a frame: `nutrient/NNNNNN.npy`, the concentration on the grid's nodes as
//! a NumPy array (format 1.0, little-endian f32 `<f4`, shape (ny, nx), row j the nodes at
//! y = origin_y + j·h), and `nutrient/NNNNNN.json`, its grid and the run's nutrient budget
//! ([`NutrientGrid`]). NNNNNN is the trajectory frame. Both are replaced atomically.

use crate::fsutil::write_atomic;
use crate::layout::RunDir;
use serde::{Deserialize, Serialize};
use std::io::Write;

/// The sidecar of one field frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NutrientGrid {
    /// the trajectory frame and its time
    pub frame: u64,
    pub time: f64,
    pub nx: usize,
    pub ny: usize,
    /// node spacing and the position of node (0, 0) (l0)
    pub spacing: f64,
    pub origin: [f64; 2],
    /// the reservoir: every node at distance ≥ radius from centre is held at c_inf
    pub centre: [f64; 2],
    pub radius: f64,
    pub c_inf: f64,
    pub half_saturation: f64,
    /// the nutrient the cells took up and the reservoir gave, from the start to this frame
    pub consumed: f64,
    pub supplied: f64,
}

/// The `.npy` bytes of a (ny, nx) f32 array (NumPy format 1.0: magic, version, header length,
/// a dict padded with spaces to a multiple of 64 bytes ending in a newline, then the data).
pub fn npy_bytes(nx: usize, ny: usize, values: &[f64]) -> Vec<u8> {
    assert_eq!(values.len(), nx * ny, "one value per node");
    let mut header = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({ny}, {nx}), }}");
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + 4 * values.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for v in values {
        out.extend_from_slice(&(*v as f32).to_le_bytes());
    }
    out
}

/// Parse what [`npy_bytes`] writes: ((ny, nx), values), or a message saying what is wrong.
pub fn parse_npy(bytes: &[u8]) -> Result<((usize, usize), Vec<f32>), String> {
    if bytes.len() < 10 || &bytes[..8] != b"\x93NUMPY\x01\x00" {
        return Err("not a NumPy 1.0 file".into());
    }
    let hl = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(bytes.get(10..10 + hl).ok_or("truncated header")?).map_err(|e| e.to_string())?;
    if !header.contains("'descr': '<f4'") || !header.contains("'fortran_order': False") {
        return Err(format!("expected a C-order '<f4' array, header {header:?}"));
    }
    let shape = header.split("'shape': (").nth(1).and_then(|s| s.split(')').next()).ok_or("no shape")?;
    let dims: Vec<usize> = shape
        .split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("shape {shape:?}: {e}"))?;
    let [ny, nx] = dims[..] else { return Err(format!("shape {shape:?}: expected two dimensions")) };
    let data = &bytes[10 + hl..];
    if data.len() != 4 * nx * ny {
        return Err(format!("{} data bytes for shape ({ny}, {nx})", data.len()));
    }
    Ok(((ny, nx), data.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()))
}

/// Write frame `grid.frame`'s field and its sidecar into the run directory (creating `nutrient/`).
pub fn write_frame(run: &RunDir, grid: &NutrientGrid, c: &[f64]) -> std::io::Result<()> {
    std::fs::create_dir_all(run.nutrient_dir())?;
    let npy = npy_bytes(grid.nx, grid.ny, c);
    write_atomic(&run.nutrient_npy(grid.frame), |w| w.write_all(&npy))?;
    let json = serde_json::to_vec_pretty(grid).map_err(std::io::Error::other)?;
    write_atomic(&run.nutrient_json(grid.frame), |w| w.write_all(&json))
}

/// On resume: remove from `nutrient/` what the uninterrupted run would not hold after its
/// first `frames` trajectory frames — the frames from `frames` on (written after the checkpoint,
/// rewritten by the resumed run, or not if it now stops sooner) and the temporary files of an
/// atomic write that a kill interrupted (`.NAME.tmp-PID`, whose PID the resumed run does not
/// share). A run without the directory has nothing to clean.
pub fn clean_after(run: &RunDir, frames: u64) -> std::io::Result<()> {
    let dir = run.nutrient_dir();
    let entries = match std::fs::read_dir(&dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e),
    };
    for entry in entries {
        let path = entry?.path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let stem = name.split('.').next().unwrap_or("");
        let stale_frame = stem.len() == 6 && stem.parse::<u64>().is_ok_and(|k| k >= frames);
        if name.starts_with('.') && name.contains(".tmp-") || stale_frame {
            std::fs::remove_file(&path)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Resume's clean-up keeps the frames before the checkpoint and removes later frames and
    /// the temporaries of an interrupted atomic write.
    #[test]
    fn clean_after_removes_later_frames_and_stray_temporaries() {
        let tmp = tempfile::tempdir().unwrap();
        let run = RunDir::new(tmp.path());
        let dir = run.nutrient_dir();
        std::fs::create_dir_all(&dir).unwrap();
        for name in ["000001.npy", "000001.json", "000002.npy", "000003.json", ".000003.npy.tmp-4242", "notes.txt"] {
            std::fs::write(dir.join(name), b"x").unwrap();
        }
        clean_after(&run, 2).unwrap();
        let mut left: Vec<String> =
            std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        left.sort();
        assert_eq!(left, ["000001.json", "000001.npy", "notes.txt"]);
        clean_after(&RunDir::new(tmp.path().join("none")), 0).unwrap();
    }

    #[test]
    fn npy_round_trips_with_an_aligned_header() {
        let v: Vec<f64> = (0..12).map(|k| k as f64 * 0.5).collect();
        let b = npy_bytes(4, 3, &v);
        let hl = u16::from_le_bytes([b[8], b[9]]) as usize;
        assert_eq!((10 + hl) % 64, 0);
        let ((ny, nx), back) = parse_npy(&b).unwrap();
        assert_eq!((ny, nx), (3, 4));
        assert_eq!(back, v.iter().map(|&x| x as f32).collect::<Vec<_>>());
        assert!(parse_npy(&b[..b.len() - 1]).is_err());
    }
}
