//! Validation of linking (known ids), trajectory velocities and MSD exponents.
mod fields_common;

use colony_analysis::defects::Defect;
use colony_analysis::msd::{defect_msd, msd, MsdParams};
use colony_analysis::tracking::{
    defect_motion, link, link_defects, motion_distributions, FrameDefects, LinkParams, TrackPoint,
};
use fields_common::Rng;

/// Five points on straight lines; point 2 is missing in frame 3 and point 4
/// appears only from frame 2. The input order is shuffled every frame.
fn synthetic(rng: &mut Rng) -> (Vec<Vec<[f64; 2]>>, Vec<Vec<usize>>) {
    let starts = [[0.0, 0.0], [3.0, 0.5], [1.0, 3.0], [4.0, 4.0], [-2.0, 2.0]];
    let vel = [[0.2, 0.1], [-0.1, 0.2], [0.15, -0.15], [0.0, -0.25], [0.25, 0.0]];
    let mut frames = Vec::new();
    let mut truth = Vec::new();
    for f in 0..8 {
        let mut ids: Vec<usize> = (0..5).filter(|&i| !(i == 2 && f == 3 || i == 4 && f < 2)).collect();
        // Fisher–Yates shuffle.
        for k in (1..ids.len()).rev() {
            ids.swap(k, (rng.uniform() * (k + 1) as f64) as usize);
        }
        let pts = ids
            .iter()
            .map(|&i| [starts[i][0] + vel[i][0] * f as f64 + 0.01 * rng.normal(), starts[i][1] + vel[i][1] * f as f64])
            .collect();
        frames.push(pts);
        truth.push(ids);
    }
    (frames, truth)
}

/// True id of every observation of each found track.
fn true_ids(tracks: &[colony_analysis::tracking::Track], truth: &[Vec<usize>]) -> Vec<Vec<usize>> {
    tracks.iter().map(|t| t.points.iter().map(|p| truth[p.frame][p.index]).collect()).collect()
}

#[test]
fn linking_recovers_ids_with_memory() {
    let (frames, truth) = synthetic(&mut Rng(3));
    let tracks = link(&frames, &LinkParams { max_displacement: 1.0, memory: 1, ..Default::default() });
    assert_eq!(tracks.len(), 5, "{tracks:?}");
    for ids in true_ids(&tracks, &truth) {
        assert!(ids.iter().all(|&i| i == ids[0]), "a track mixes points {ids:?}");
    }
    let gap = tracks.iter().find(|t| truth[t.points[0].frame][t.points[0].index] == 2).unwrap();
    assert_eq!(gap.points.iter().map(|p| p.frame).collect::<Vec<_>>(), vec![0, 1, 2, 4, 5, 6, 7]);
    // Without memory the point missing in frame 3 starts a new trajectory.
    let tracks = link(&frames, &LinkParams { max_displacement: 1.0, memory: 0, ..Default::default() });
    assert_eq!(tracks.len(), 6);
    // With too small a search radius nothing links.
    assert_eq!(
        link(&frames, &LinkParams { max_displacement: 0.05, memory: 1, ..Default::default() }).len(),
        frames.iter().map(Vec::len).sum::<usize>()
    );
}

#[test]
fn defect_linking_keeps_charges_apart_and_velocities() {
    // A +1/2 and a −1/2 defect cross paths; they must never be linked together.
    let d = |x: f64, y: f64, charge: f64| Defect {
        x,
        y,
        charge,
        heading: (charge > 0.0).then_some([1.0, 0.0]),
        candidates: 16,
    };
    let frames: Vec<Vec<Defect>> =
        (0..6).map(|f| vec![d(0.1 * f as f64, 0.0, 0.5), d(0.5 - 0.1 * f as f64, 0.0, -0.5)]).collect();
    let tracks = link_defects(&frames, &LinkParams::default());
    assert_eq!(tracks.len(), 2);
    assert_eq!(tracks[0].charge, 0.5);
    assert!(tracks
        .iter()
        .all(|t| t.points.len() == 6 && t.points.iter().all(|p| frames[p.frame][p.index].charge == t.charge)));
    let info: Vec<FrameDefects> =
        (0..6).map(|f| FrameDefects::new(0.5 * f as f64, (-1.0, 0.0), frames[f].clone(), None)).collect();
    let rows = defect_motion(&tracks, &info);
    for r in &rows {
        let want = if r.charge > 0.0 { 0.2 } else { -0.2 };
        let v = r.v_track.unwrap();
        assert!((v[0] - want).abs() < 1e-12 && v[1].abs() < 1e-12, "{r:?}");
        assert_eq!(r.radial, Some([1.0, 0.0]));
    }
    let plus = motion_distributions(&rows, 0.5, 4);
    assert!((plus.heading_track.mean - 0.2).abs() < 1e-12);
    assert!((plus.radial_track.mean - 0.2).abs() < 1e-12);
    assert_eq!(plus.heading_angle.n, 6);
    assert!(plus.heading_angle.mean.abs() < 1e-12);
    // Per-charge MSD: both move ballistically at 0.2 per unit time → MSD = 0.04 τ².
    let times: Vec<f64> = info.iter().map(|i| i.time).collect();
    for q in [0.5, -0.5] {
        let m = defect_msd(&tracks, &times, q, &MsdParams { min_pairs: 1, ..Default::default() });
        assert!((m.exponent.unwrap() - 2.0).abs() < 1e-9 && (m.prefactor.unwrap() - 0.04).abs() < 1e-9, "{m:?}");
        assert_eq!(m.pairs[0], 5);
    }
    let minus = motion_distributions(&rows, -0.5, 4);
    assert!((minus.speed_track.mean - 0.2).abs() < 1e-12);
    assert_eq!(minus.heading_track.n, 0);
}

#[test]
fn msd_exponents_ballistic_and_diffusive() {
    let mut rng = Rng(5);
    let times: Vec<f64> = (0..200).map(|f| 0.1 * f as f64).collect();
    // Ballistic, random velocities.
    let ball: Vec<Vec<TrackPoint>> = (0..20)
        .map(|_| {
            let (vx, vy) = (rng.normal(), rng.normal());
            (0..100).map(|f| TrackPoint { frame: f, index: 0, x: vx * times[f], y: vy * times[f] }).collect()
        })
        .collect();
    let r = msd(&ball, &times, &MsdParams::default());
    assert!((r.exponent.unwrap() - 2.0).abs() < 1e-9, "ballistic α = {:?}", r.exponent);
    // Random walk, D = 0.5 per unit time: MSD = 4Dτ = 2τ.
    let walk: Vec<Vec<TrackPoint>> = (0..300)
        .map(|_| {
            let (mut x, mut y) = (0.0, 0.0);
            (0..200)
                .map(|f| {
                    if f > 0 {
                        x += (0.1f64).sqrt() * rng.normal();
                        y += (0.1f64).sqrt() * rng.normal();
                    }
                    TrackPoint { frame: f, index: 0, x, y }
                })
                .collect()
        })
        .collect();
    let r = msd(&walk, &times, &MsdParams { max_lag: Some(50), ..Default::default() });
    let a = r.exponent.unwrap();
    assert!((a - 1.0).abs() < 0.05, "random walk α = {a}");
    assert!((r.prefactor.unwrap() - 2.0).abs() < 0.2, "K = {:?}", r.prefactor);
    assert!((r.lag_time[0] - 0.1).abs() < 1e-12 && r.lag_frames[0] == 1);
}
