//! What a run writes: GSD frames (hoomd schema), the lineage CSV, run.json.
//! The layout is specified in docs/OUTPUT.md.

use crate::colony::State;
use crate::params::Params;
use colony_gsd::hoomd::{HoomdFrame, LogArray};
use std::io::Write;
use std::path::Path;

pub const TRAJECTORY: &str = "trajectory.gsd";
pub const LINEAGE: &str = "lineage.csv";
pub const RUN_JSON: &str = "run.json";
pub const CHECKPOINT: &str = "checkpoint.bin";
pub const FAILURE_GSD: &str = "failure.gsd";

/// The hoomd frame of a state. Positions and orientations are f32 (the schema's
/// types); the simulation itself runs in f64.
pub fn hoomd_frame(state: &State, params: &Params) -> HoomdFrame {
    let c = &state.colony;
    let n = c.len();
    let d0 = params.diameter();
    let mut extent: f64 = 0.0;
    for i in 0..n {
        extent = extent.max(c.x[i].abs().max(c.y[i].abs()) + 0.5 * c.length[i] + d0);
    }
    // box: a square centred on the origin holding every rod with a margin, rounded up
    // to a whole l0 so that it changes only occasionally
    let l = (2.0 * extent + 1.0).ceil() as f32;
    let lin = &state.lineage;
    HoomdFrame {
        step: state.step,
        box_: [l, l, 0.0, 0.0, 0.0, 0.0],
        dimensions: 2,
        types: vec!["rod".to_string()],
        typeid: vec![0; n],
        position: (0..n).map(|i| [c.x[i] as f32, c.y[i] as f32, 0.0]).collect(),
        orientation: (0..n)
            .map(|i| {
                let (s, co) = (0.5 * c.theta[i]).sin_cos();
                [co as f32, 0.0, 0.0, s as f32]
            })
            .collect(),
        diameter: vec![d0 as f32; n],
        log_particles: vec![
            ("length".into(), LogArray::F32 { m: 1, data: c.length.iter().map(|&v| v as f32).collect() }),
            ("cell_id".into(), LogArray::I64 { m: 1, data: c.id.iter().map(|&v| v as i64).collect() }),
            (
                "parent_id".into(),
                LogArray::I64 {
                    m: 1,
                    data: c.id.iter().map(|&v| lin.get(v).parent.map_or(-1, |p| p as i64)).collect(),
                },
            ),
            (
                "generation".into(),
                LogArray::I32 { m: 1, data: c.id.iter().map(|&v| lin.get(v).generation as i32).collect() },
            ),
            ("growth_rate".into(), LogArray::F32 { m: 1, data: c.growth_rate.iter().map(|&v| v as f32).collect() }),
            (
                "velocity".into(),
                LogArray::F32 { m: 2, data: (0..n).flat_map(|i| [c.vx[i] as f32, c.vy[i] as f32]).collect() },
            ),
            ("angular_velocity".into(), LogArray::F32 { m: 1, data: c.omega.iter().map(|&v| v as f32).collect() }),
        ],
        log_scalars: vec![("time".into(), LogArray::F64 { m: 1, data: vec![state.time] })],
    }
}

/// Write `bytes` to `path` atomically: a temporary file in the same directory,
/// synced, then renamed over the target (and the directory synced), so a
/// reader sees the old file or the new one, never a torn one.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let tmp = dir.join(format!(".{}.tmp", path.file_name().unwrap().to_string_lossy()));
    {
        let f = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::new(f);
        write(&mut w)?;
        w.flush()?;
        w.get_ref().sync_all()?;
    }
    std::fs::rename(&tmp, path)?;
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// RFC 3339 UTC time stamp of a system time (no time-zone database needed).
pub fn rfc3339(t: std::time::SystemTime) -> String {
    let secs = t.duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // civil-from-days (H. Hinnant)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = if m <= 2 { y + 1 } else { y };
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc3339_known_dates() {
        let at = |s: u64| rfc3339(std::time::UNIX_EPOCH + std::time::Duration::from_secs(s));
        assert_eq!(at(0), "1970-01-01T00:00:00Z");
        assert_eq!(at(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(at(1_796_992_496), "2026-12-11T12:34:56Z");
    }
}
