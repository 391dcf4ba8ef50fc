//! A synthetic `colony run` directory: a colony that doubles every frame on a grid
//! (frame k has 2^k rods; cell (i, j) of frame k descends from cell (i/2, j) or (i, j/2)
//! of frame k − 1), rods arranged around a +1/2 defect (θ = φ/2), expanding radially.
//! Written with colony-gsd exactly as `colony run` writes (hoomd schema, lineage.csv, run.json).

use colony_gsd::hoomd::{write_frame, HoomdFrame, LogArray};
use colony_gsd::GsdWriter;
use std::fmt::Write as _;
use std::path::Path;

pub const FRAMES: u32 = 8; // 1 … 128 rods

fn dims(k: u32) -> (usize, usize) {
    (1 << k.div_ceil(2), 1 << (k / 2))
}

fn id(k: u32, i: usize, j: usize) -> i64 {
    let (w, _) = dims(k);
    ((1i64 << k) - 1) + (j * w + i) as i64
}

fn parent(k: u32, i: usize, j: usize) -> i64 {
    if k == 0 {
        -1
    } else if k % 2 == 1 {
        id(k - 1, i / 2, j)
    } else {
        id(k - 1, i, j / 2)
    }
}

/// Write the run into `dir` (created) with aspect ratio `ar`.
pub fn write_run(dir: &Path, ar: f64) {
    std::fs::create_dir_all(dir).unwrap();
    let d0 = 1.0 / ar;
    let (spacing, length) = (0.55, 0.5f64.max(d0));
    let mut w = GsdWriter::create(dir.join("trajectory.gsd"), "test", "hoomd", (1, 4)).unwrap();
    let mut lineage = String::from("cell_id,parent_id,birth_time,division_time,generation,growth_rate\n");
    for k in 0..FRAMES {
        let t = k as f64 * std::f64::consts::LN_2;
        let (wd, ht) = dims(k);
        let (mut pos, mut ori, mut ids, mut par, mut vel, mut len) = (vec![], vec![], vec![], vec![], vec![], vec![]);
        for j in 0..ht {
            for i in 0..wd {
                let x = (i as f64 - (wd as f64 - 1.0) / 2.0) * spacing;
                let y = (j as f64 - (ht as f64 - 1.0) / 2.0) * spacing;
                let theta = 0.5 * y.atan2(x);
                pos.push([x as f32, y as f32, 0.0]);
                ori.push([(0.5 * theta).cos() as f32, 0.0, 0.0, (0.5 * theta).sin() as f32]);
                ids.push(id(k, i, j));
                par.push(parent(k, i, j));
                vel.extend([0.5 * x as f32, 0.5 * y as f32]);
                len.push(length as f32);
                let p = parent(k, i, j);
                let division = if k + 1 < FRAMES { format!("{}", t + std::f64::consts::LN_2) } else { String::new() };
                let _ = writeln!(
                    lineage,
                    "{},{},{},{},{},1",
                    id(k, i, j),
                    if p < 0 { String::new() } else { p.to_string() },
                    t,
                    division,
                    k
                );
            }
        }
        let n = pos.len();
        let f = HoomdFrame {
            step: k as u64,
            box_: [40.0, 40.0, 0.0, 0.0, 0.0, 0.0],
            dimensions: 2,
            types: vec!["rod".into()],
            typeid: vec![0; n],
            position: pos,
            orientation: ori,
            diameter: vec![d0 as f32; n],
            log_particles: vec![
                ("length".into(), LogArray::F32 { m: 1, data: len }),
                ("cell_id".into(), LogArray::I64 { m: 1, data: ids }),
                ("parent_id".into(), LogArray::I64 { m: 1, data: par }),
                ("velocity".into(), LogArray::F32 { m: 2, data: vel }),
            ],
            log_scalars: vec![("time".into(), LogArray::F64 { m: 1, data: vec![t] })],
        };
        write_frame(&mut w, &f, k == 0).unwrap();
    }
    drop(w);
    std::fs::write(dir.join("lineage.csv"), lineage).unwrap();
    let params = serde_json::json!({ "aspect_ratio": ar, "seed": 1, "initial": "single" });
    write_run_json(dir, params, "explicit", 0, 0.0, FRAMES as u64);
}

/// A complete run.json in `dir` with `params` (its seed, when it names one, is the run's), the
/// integrator, and the final cells, time and frames; every other field empty.
pub fn write_run_json(dir: &Path, params: serde_json::Value, integrator: &str, cells: usize, time: f64, frames: u64) {
    let run = colony_format::RunJson {
        format_version: colony_format::RUN_JSON_FORMAT,
        colony_version: "test".into(),
        status: colony_format::run_json::RunStatus::Complete,
        stop_reason: "synthetic".into(),
        params_hash: Some(colony_format::run_json::params_hash(&params)),
        seed: params.get("seed").and_then(|s| s.as_u64()).unwrap_or(1),
        params,
        integrator: integrator.into(),
        threads: 1,
        start_time: String::new(),
        end_time: String::new(),
        wall_time_s: 0.0,
        steps: 0,
        cells,
        cells_ever: 0,
        time,
        frames,
        divisions: 0,
        neighbor_rebuilds: 0,
        pair_evaluations: 0,
        error: None,
        geometry: None,
        deaths: None,
        outflows: None,
        extensions: Vec::new(),
    };
    colony_format::run_json::write(&dir.join(colony_format::layout::RUN_JSON), &run).unwrap();
}

const TRACKS_HEADER: &str = "track,frame,time,charge,x,y,heading_x,heading_y,radial_x,radial_y,vx_track,vy_track,vx_field,vy_field,heading_angle";

/// A run directory known only by run.json (with `params`) and the analysis tables, in the
/// columns crates/analysis writes; `tracks`: rows of tracks.csv and
/// the (msd, pairs) of the single lag of msd_plus.csv, or None for a run without them.
pub fn write_tables(dir: &Path, params: serde_json::Value, tau: f64, h0: f64, tracks: Option<(&str, f64, usize)>) {
    let a = dir.join("analysis");
    std::fs::create_dir_all(&a).unwrap();
    write_run_json(dir, params, "implicit", 150, 1.0, 2);
    std::fs::write(a.join(colony_format::layout::SUMMARY), format!("{{\"tau_bar\": {tau}, \"tracks_plus\": 1.0}}\n"))
        .unwrap();
    std::fs::write(
        a.join("frames.csv"),
        format!(
            "frame,time,n_cells,S,director,correlation_length,S_field_mean,defects_plus,defects_minus,mask_area,rod_area,tau_mean,tau_sd,H0,H0_sd,H0_pairs,H0_pairs_sd\n\
             0,0,1,1,0,,,0,0,0,0.05,,,,,,\n\
             1,1,150,0.5,0.1,0.8,0.9,1,1,10,9,{tau},0.5,{h0},0.25,0.3,0.01\n"
        ),
    )
    .unwrap();
    std::fs::write(a.join("order.csv"), "r_lo,r_hi,r,pairs,g_N,cos2\n0,0.5,0.25,10,0.9,0.8\n0.5,1,0.75,20,0.5,0.4\n")
        .unwrap();
    std::fs::write(
        a.join("tau_time.csv"),
        format!("time,n_cells,n_defined,tau_mean,tau_sd,r_cut\n0,1,0,,,0.5\n1,150,150,{tau},0.5,0.5\n"),
    )
    .unwrap();
    let msd = |m: f64, n: usize| format!("lag_frames,lag_time,msd,pairs\n1,1,{m},{n}\n");
    if let Some((rows, m, n)) = tracks {
        std::fs::write(a.join("tracks.csv"), format!("{TRACKS_HEADER}\n{rows}")).unwrap();
        std::fs::write(a.join("msd_plus.csv"), msd(m, n)).unwrap();
        std::fs::write(a.join("msd_minus.csv"), "lag_frames,lag_time,msd,pairs\n").unwrap();
    } else {
        // msd tables alone (as the study commits at most aspect ratios) do not make defect data
        std::fs::write(a.join("msd_plus.csv"), msd(100.0, 50)).unwrap();
    }
}

/// Width, height and pixels per metre (pHYs) of a PNG, decoding every pixel.
pub fn png_info(path: &Path) -> (u32, u32, Option<u32>) {
    let dec = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    let phys = r.info().pixel_dims.map(|p| p.xppu);
    (info.width, info.height, phys)
}
