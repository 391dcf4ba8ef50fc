//! Fixtures for the `colony analyze` tests: a small synthetic run (frames with a known
//! +1/2 defect, a known lineage and uniform expansion), written as a `colony run`
//! directory with colony-gsd, or as a rod table.
#![allow(dead_code)]

#[path = "../fields_common/mod.rs"]
pub mod fields_common;

use colony_analysis::lineage::LineageRecord;
use colony_analysis::{Rod, Snapshot};
use colony_gsd::hoomd::{write_frame, HoomdFrame, LogArray, SCHEMA, SCHEMA_VERSION};
use colony_gsd::GsdWriter;
use std::path::Path;

pub const D0: f64 = 0.1;
/// Expansion rate of the fixture: positions r(t) = r0·e^{C t}, velocities C·r.
pub const C: f64 = 0.5;

/// A lineage of `levels` full binary generations (heap numbering: cell i > 0 has parent
/// (i − 1)/2), so τ between leaves is 2 × generations to their common ancestor.
pub fn heap_lineage(levels: u32) -> Vec<LineageRecord> {
    let n = (1u64 << (levels + 1)) - 1;
    (0..n).map(|i| LineageRecord::new(i, if i == 0 { None } else { Some((i - 1) / 2) })).collect()
}

/// Rods by RSA in a disk of `radius` on the director θ = φ/2 (one +1/2 defect at the
/// origin, heading −x), ids = leaves of [`heap_lineage`] (at most one rod per leaf), over
/// `frames` frames at interval 0.05 of positions moving as r0·e^{C t} (rod lengths fixed).
pub fn defect_run(radius: f64, levels: u32, frames: usize) -> Vec<Snapshot> {
    let rods = fields_common::rsa_disk((0.0, 0.0), radius, 0.3, D0, |x, y| 0.5 * y.atan2(x), 7);
    let first_leaf = (1u64 << levels) - 1;
    assert!(rods.len() as u64 <= first_leaf + 1, "{} rods, {} leaves", rods.len(), first_leaf + 1);
    (0..frames)
        .map(|k| {
            let t = 0.05 * k as f64;
            let s = (C * t).exp();
            let rs = rods
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let id = first_leaf + i as u64;
                    Rod {
                        x: r.x * s,
                        y: r.y * s,
                        vx: C * r.x * s,
                        vy: C * r.y * s,
                        id: Some(id),
                        parent: Some((id - 1) / 2),
                        ..r.clone()
                    }
                })
                .collect();
            Snapshot::new(rs, D0, t)
        })
        .collect()
}

/// Writes `frames` as `dir/trajectory.gsd` in the layout of `colony run`
/// (crates/sim/src/run/output.rs) and `lineage` as `dir/lineage.csv`.
pub fn write_run(dir: &Path, frames: &[Snapshot], lineage: &[LineageRecord]) {
    std::fs::create_dir_all(dir).unwrap();
    let mut w = GsdWriter::create(dir.join("trajectory.gsd"), "colony test", SCHEMA, SCHEMA_VERSION).unwrap();
    for (k, f) in frames.iter().enumerate() {
        let n = f.rods.len();
        let hf = HoomdFrame {
            step: k as u64,
            box_: [20.0, 20.0, 0.0, 0.0, 0.0, 0.0],
            dimensions: 2,
            types: vec!["rod".into()],
            typeid: vec![0; n],
            position: f.rods.iter().map(|r| [r.x as f32, r.y as f32, 0.0]).collect(),
            orientation: f
                .rods
                .iter()
                .map(|r| {
                    let (s, c) = (0.5 * r.theta).sin_cos();
                    [c as f32, 0.0, 0.0, s as f32]
                })
                .collect(),
            diameter: vec![f.diameter as f32; n],
            log_particles: vec![
                ("length".into(), LogArray::F32 { m: 1, data: f.rods.iter().map(|r| r.length as f32).collect() }),
                ("cell_id".into(), LogArray::I64 { m: 1, data: f.rods.iter().map(|r| r.id.unwrap() as i64).collect() }),
                (
                    "parent_id".into(),
                    LogArray::I64 { m: 1, data: f.rods.iter().map(|r| r.parent.map_or(-1, |p| p as i64)).collect() },
                ),
                (
                    "velocity".into(),
                    LogArray::F32 { m: 2, data: f.rods.iter().flat_map(|r| [r.vx as f32, r.vy as f32]).collect() },
                ),
            ],
            log_scalars: vec![("time".into(), LogArray::F64 { m: 1, data: vec![f.time] })],
        };
        write_frame(&mut w, &hf, k == 0).unwrap();
    }
    drop(w);
    let mut text = String::from("cell_id,parent_id\n");
    for r in lineage {
        text += &format!("{},{}\n", r.cell_id, r.parent_id.map(|p| p.to_string()).unwrap_or_default());
    }
    std::fs::write(dir.join("lineage.csv"), text).unwrap();
}

/// The same frames as f32 would store them: what reading the GSD must give.
pub fn as_stored(frames: &[Snapshot]) -> Vec<Snapshot> {
    frames
        .iter()
        .map(|f| {
            let rods = f
                .rods
                .iter()
                .map(|r| {
                    let (s, c) = (0.5 * r.theta).sin_cos();
                    Rod {
                        x: r.x as f32 as f64,
                        y: r.y as f32 as f64,
                        theta: 2.0 * (s as f32 as f64).atan2(c as f32 as f64),
                        length: r.length as f32 as f64,
                        vx: r.vx as f32 as f64,
                        vy: r.vy as f32 as f64,
                        ..r.clone()
                    }
                })
                .collect();
            Snapshot::new(rods, f.diameter, f.time)
        })
        .collect()
}

/// A rod table with every column (f64 printed round-trip exact by `{}`).
pub fn table_text(frames: &[Snapshot], with_allele: Option<&dyn Fn(&Rod) -> u32>) -> String {
    let mut t = String::from(if with_allele.is_some() {
        "frame,x,y,theta,length,vx,vy,id,parent,allele\n"
    } else {
        "frame,x,y,theta,length,vx,vy,id,parent\n"
    });
    for f in frames {
        for r in &f.rods {
            t += &format!(
                "{},{},{},{},{},{},{},{},{}",
                f.time,
                r.x,
                r.y,
                r.theta,
                r.length,
                r.vx,
                r.vy,
                r.id.unwrap(),
                r.parent.map_or(-1, |p| p as i64)
            );
            if let Some(a) = with_allele {
                t += &format!(",{}", a(r));
            }
            t += "\n";
        }
    }
    t
}

/// A fresh temporary directory.
pub fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("colony-analyze-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
