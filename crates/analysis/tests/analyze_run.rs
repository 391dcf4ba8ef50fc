//! `colony analyze` on runs: the run-directory reader against what `colony run` writes,
//! and the analysis of a written-then-read run against the analysis of the snapshots in
//! memory (and of the same frames as a rod table).

mod analyze_common;
use analyze_common::*;

use colony_analysis::input::{load_input, Input};
use colony_analysis::lineage::{Lineage, MissingParents};
use colony_analysis::outputs::summary;
use colony_analysis::pipeline::{analyze, AnalysisParams};
use colony_analysis::run_dir::RunReader;
use serde_json::Value;

fn params() -> AnalysisParams {
    let mut p = AnalysisParams::default();
    p.mixing.ensemble = 3;
    p
}

fn summarise(input: &Input) -> serde_json::Map<String, Value> {
    summary(&analyze(input, &params(), None, &mut |_, _, _| {}).unwrap())
}

#[test]
fn reader_recovers_what_colony_run_writes() {
    let frames = defect_run(1.4, 8, 3);
    let dir = tmp("reader");
    write_run(&dir, &frames, &heap_lineage(8));
    let r = RunReader::open(&dir).unwrap();
    assert_eq!(r.frame_count(), 3);
    let stored = as_stored(&frames);
    for k in 0..3 {
        let s = r.snapshot(k).unwrap();
        assert_eq!(r.particles(k).unwrap(), frames[k].rods.len());
        // The diameter is the decimal that was written, not 0.1f32 widened.
        assert_eq!(s.diameter, 0.1);
        assert_eq!(s.time, frames[k].time);
        assert_eq!(s, stored[k]);
        for (a, b) in s.rods.iter().zip(&frames[k].rods) {
            // θ from the quaternion: same axis as written, to f32 precision (θ ≡ θ + π).
            let d = (a.theta - b.theta).rem_euclid(std::f64::consts::PI);
            assert!(d.min(std::f64::consts::PI - d) < 1e-6, "θ {} vs {}", a.theta, b.theta);
            assert!((a.x - b.x).abs() < 1e-6 && (a.vx - b.vx).abs() < 1e-6);
            assert_eq!((a.id, a.parent), (b.id, b.parent));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn written_then_read_run_analyses_like_the_snapshots_in_memory() {
    let frames = defect_run(1.4, 8, 3);
    let lin_records = heap_lineage(8);
    let dir = tmp("roundtrip");
    write_run(&dir, &frames, &lin_records);
    let n_min = params().mixing.n_min;
    let from_disk = load_input(&dir, None, "all", n_min).unwrap();
    let lin = Lineage::from_records(lin_records, MissingParents::Error, "memory", None).unwrap();
    // Same values as stored (f32): identical results, number for number.
    let in_memory = Input::from_snapshots(as_stored(&frames), Some(lin.clone()), n_min);
    let a = summarise(&from_disk);
    assert_eq!(a, summarise(&in_memory));
    // The f64 originals: equal to f32 precision; counts identical.
    let b = summarise(&Input::from_snapshots(frames.clone(), Some(lin), n_min));
    for (k, v) in &a {
        match (v.as_f64(), b[k].as_f64()) {
            (Some(x), Some(y)) => assert!((x - y).abs() <= 1e-4 * (1.0 + y.abs()), "{k}: {x} vs {y}"),
            _ => assert_eq!(v, &b[k], "{k}"),
        }
    }
    // Known answers of the fixture: one +1/2 defect per frame, every measure present.
    assert_eq!(a["defects_plus"], 1.0);
    assert_eq!(a["defects_minus"], 0.0);
    assert_eq!(a["n_frames"], 3.0);
    for key in ["tau_bar", "H0_mean", "H0_pairs_mean", "S", "ftle_mean", "ftle_relative_mean", "dilation_rate"] {
        assert!(a[key].is_number(), "{key} = {}", a[key]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rod_table_of_the_same_frames_analyses_identically() {
    let frames = defect_run(1.4, 8, 3);
    let dir = tmp("table");
    let csv = dir.join("rods.csv");
    std::fs::write(&csv, table_text(&frames, None)).unwrap();
    let n_min = params().mixing.n_min;
    let from_table = load_input(&csv, Some(D0), "all", n_min).unwrap();
    // A table's lineage is what its id/parent columns say (unseen parents are founders).
    let lin = Lineage::from_snapshots(&frames, MissingParents::AddFounders).unwrap();
    assert_eq!(summarise(&from_table), summarise(&Input::from_snapshots(frames, Some(lin), n_min)));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_selection_keeps_the_allele_assignment_frame_of_the_whole_run() {
    let frames = defect_run(1.4, 8, 3);
    let dir = tmp("select");
    write_run(&dir, &frames, &heap_lineage(8));
    let n_min = params().mixing.n_min;
    let all = load_input(&dir, None, "all", n_min).unwrap();
    let last = load_input(&dir, None, "-1", n_min).unwrap();
    assert_eq!(last.indices, vec![2]);
    assert_eq!(last.assignment.as_ref().unwrap().0, 0);
    // Alleles assigned at frame 0 either way, so H0 at frame 2 is the same.
    let (a, b) = (summarise(&all), summarise(&last));
    for key in ["H0_mean", "H0_sd", "H0_pairs_mean", "H0_time", "tau_bar", "S", "defects_plus"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    // Assignment at the first frame with ≥ n_min cells: none here with n_min above N.
    let none = load_input(&dir, None, "all", 10_000).unwrap();
    assert!(none.assignment.is_none());
    std::fs::remove_dir_all(&dir).unwrap();
}
