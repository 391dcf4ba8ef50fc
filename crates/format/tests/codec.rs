//! The rod-frame codec: what is written reads back (to the schema's f32), through a real GSD
//! file, and every kind of damage to a frame is an error naming file, frame, chunk, particle.

use colony_format::codec::{decode, encode};
use colony_format::trajectory::{create, write_frame};
use colony_format::{CellFrame, FrameError, TrajectoryReader};
use colony_gsd::hoomd::LogArray;
use proptest::prelude::*;
use std::path::Path;

fn frame(n: usize, seed: f64) -> CellFrame {
    let r = |i: usize, k: f64| ((i as f64 + 1.0) * (seed + k)).sin();
    CellFrame {
        step: 17,
        time: Some(0.25 * seed),
        diameter: 0.1,
        x: (0..n).map(|i| 3.0 * r(i, 0.1)).collect(),
        y: (0..n).map(|i| 3.0 * r(i, 0.2)).collect(),
        theta: (0..n).map(|i| 3.0 * r(i, 0.3)).collect(),
        length: (0..n).map(|i| 0.75 + 0.2 * r(i, 0.4)).collect(),
        velocity: Some((0..n).map(|i| [r(i, 0.5), r(i, 0.6)]).collect()),
        angular_velocity: Some((0..n).map(|i| r(i, 0.7)).collect()),
        cell_id: Some((0..n as u64).map(|i| 2 * i + 1).collect()),
        parent_id: Some((0..n as u64).map(|i| if i == 0 { None } else { Some(i - 1) }).collect()),
        generation: Some((0..n as u32).collect()),
        growth_rate: Some((0..n).map(|i| 1.0 + 0.5 * r(i, 0.8)).collect()),
        strain: None,
        strain_names: None,
    }
}

fn f32s(v: &[f64]) -> Vec<f64> {
    v.iter().map(|&x| x as f32 as f64).collect()
}

/// θ is apolar only through the analysis; the codec keeps it to within f32 rounding mod 2π.
fn same_angle(a: f64, b: f64) -> bool {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d) < 1e-6
}

fn assert_round_trip(f: &CellFrame, back: &CellFrame) {
    assert_eq!(back.step, f.step);
    assert_eq!(back.time, f.time);
    assert_eq!(back.diameter, 0.1, "the diameter reads back as the decimal it was written from");
    assert_eq!(back.x, f32s(&f.x));
    assert_eq!(back.y, f32s(&f.y));
    assert_eq!(back.length, f32s(&f.length));
    for (a, b) in f.theta.iter().zip(&back.theta) {
        assert!(same_angle(*a, *b), "θ {a} came back as {b}");
    }
    assert_eq!(back.cell_id, f.cell_id);
    assert_eq!(back.parent_id, f.parent_id);
    assert_eq!(back.generation, f.generation);
    assert_eq!(back.growth_rate.as_deref(), Some(&f32s(f.growth_rate.as_ref().unwrap())[..]));
    assert_eq!(back.angular_velocity.as_deref(), Some(&f32s(f.angular_velocity.as_ref().unwrap())[..]));
    let v: Vec<[f64; 2]> =
        f.velocity.as_ref().unwrap().iter().map(|&[a, b]| [a as f32 as f64, b as f32 as f64]).collect();
    assert_eq!(back.velocity.as_ref(), Some(&v));
    assert_eq!(back.strain, f.strain);
    assert_eq!(back.strain_names, f.strain_names);
}

/// Strains are the GSD's types: `typeid` the index, `types` the names; a frame without them
/// has the one type `rod` (the bytes of a run without a strain table) and reads back as `None`.
#[test]
fn strains_are_typeid_and_types_and_a_frame_without_them_is_one_rod_type() {
    let plain = frame(5, 0.3);
    let h = encode(&plain);
    assert_eq!((h.types.clone(), h.typeid.clone()), (vec!["rod".to_string()], vec![0; 5]));
    assert_eq!(decode(&h, Path::new("t.gsd"), 0).unwrap().strain, None);
    let mixed = CellFrame {
        strain: Some(vec![1, 0, 2, 2, 1]),
        strain_names: Some(vec!["wild".into(), "fast".into(), "long".into()]),
        ..frame(5, 0.3)
    };
    let h = encode(&mixed);
    assert_eq!(h.typeid, vec![1, 0, 2, 2, 1]);
    assert_eq!(h.types, vec!["wild", "fast", "long"]);
    assert_round_trip(&mixed, &decode(&h, Path::new("t.gsd"), 0).unwrap());
    // a typeid beyond the type list is refused, naming the chunk and the particle
    let mut bad = h.clone();
    bad.typeid[3] = 7;
    let e = decode(&bad, Path::new("t.gsd"), 0).unwrap_err().to_string();
    assert!(e.contains("particles/typeid") && e.contains("7"), "{e}");
}

#[test]
fn frames_read_back_through_a_gsd_file() {
    let t = tempfile::tempdir().unwrap();
    let p = t.path().join("trajectory.gsd");
    let frames = [frame(5, 1.0), frame(9, 2.0), frame(0, 3.0)];
    let mut w = create(&p, "codec test").unwrap();
    for (k, f) in frames.iter().enumerate() {
        write_frame(&mut w, f, k == 0).unwrap();
    }
    drop(w);
    let r = TrajectoryReader::open(t.path()).unwrap();
    assert_eq!(r.frame_count(), 3);
    for (k, f) in frames.iter().enumerate() {
        assert_eq!(r.particles(k).unwrap(), f.len());
        assert_eq!(r.time(k).unwrap(), f.time);
        let back = r.read(k).unwrap();
        if f.is_empty() {
            assert!(back.is_empty() && back.diameter.is_nan());
        } else {
            assert_round_trip(f, &back);
        }
    }
}

#[test]
fn the_box_holds_every_rod_and_is_a_whole_number_of_l0() {
    let f = frame(40, 1.5);
    let h = encode(&f);
    let l = h.box_[0] as f64;
    assert_eq!(l, l.round());
    for i in 0..f.len() {
        let reach = f.x[i].abs().max(f.y[i].abs()) + 0.5 * f.length[i] + f.diameter;
        assert!(reach <= 0.5 * l, "rod {i} reaches {reach}, box half-width {}", 0.5 * l);
    }
}

proptest! {
    #[test]
    fn any_finite_frame_round_trips(n in 1usize..40, seed in 0.1f64..100.0) {
        let f = frame(n, seed);
        assert_round_trip(&f, &decode(&encode(&f), Path::new("t.gsd"), 0).unwrap());
    }
}

fn set_log(h: &mut colony_gsd::hoomd::HoomdFrame, name: &str, a: LogArray) {
    h.log_particles.iter_mut().find(|(k, _)| k == name).unwrap().1 = a;
}

#[test]
fn damage_is_an_error_naming_the_chunk_and_particle() {
    let f = frame(4, 1.0);
    let err = |h: &colony_gsd::hoomd::HoomdFrame| decode(h, Path::new("runs/x/trajectory.gsd"), 7).unwrap_err();
    type Damage = Box<dyn Fn(&mut colony_gsd::hoomd::HoomdFrame)>;
    let cases: Vec<(Damage, &str)> = vec![
        (Box::new(|h| h.log_particles.retain(|(k, _)| k != "length")), "chunk `log/particles/length` is missing"),
        (Box::new(|h| h.position[2][0] = f32::NAN), "chunk `particles/position`, particle 2"),
        (Box::new(|h| h.orientation[1] = [0.0; 4]), "chunk `particles/orientation`, particle 1"),
        (Box::new(|h| h.diameter[3] = 0.2), "chunk `particles/diameter`, particle 3"),
        (Box::new(|h| h.diameter = vec![-1.0; 4]), "chunk `particles/diameter`, particle 0"),
        (
            Box::new(|h| set_log(h, "length", LogArray::F32 { m: 1, data: vec![1.0, 1.0, 0.0, 1.0] })),
            "chunk `log/particles/length`, particle 2",
        ),
        (
            Box::new(|h| set_log(h, "length", LogArray::F32 { m: 1, data: vec![1.0; 3] })),
            "chunk `log/particles/length`: has 3 values",
        ),
        (
            Box::new(|h| set_log(h, "cell_id", LogArray::I64 { m: 1, data: vec![0, 1, -5, 3] })),
            "chunk `log/particles/cell_id`, particle 2: -5 is negative",
        ),
        (
            Box::new(|h| set_log(h, "parent_id", LogArray::I64 { m: 1, data: vec![-1, -2, 0, 1] })),
            "chunk `log/particles/parent_id`, particle 1",
        ),
        (
            Box::new(|h| set_log(h, "generation", LogArray::I32 { m: 1, data: vec![0, 1, 2, -1] })),
            "chunk `log/particles/generation`, particle 3",
        ),
        (
            Box::new(|h| {
                set_log(
                    h,
                    "velocity",
                    LogArray::F32 { m: 2, data: vec![0.0, 0.0, 0.0, f32::INFINITY, 0.0, 0.0, 0.0, 0.0] },
                )
            }),
            "chunk `log/particles/velocity`, particle 1",
        ),
        (
            Box::new(|h| set_log(h, "growth_rate", LogArray::Text("x".into()))),
            "chunk `log/particles/growth_rate`: is text",
        ),
        (
            Box::new(|h| h.log_scalars = vec![("time".into(), LogArray::F64 { m: 1, data: vec![f64::NAN] })]),
            "chunk `log/time`",
        ),
    ];
    for (damage, needle) in cases {
        let mut h = encode(&f);
        damage(&mut h);
        let e = err(&h).to_string();
        assert!(e.starts_with("runs/x/trajectory.gsd: frame 7: "), "{e}");
        assert!(e.contains(needle), "expected {needle:?} in {e:?}");
    }
    let t = tempfile::tempdir().unwrap();
    assert!(matches!(TrajectoryReader::open(&t.path().join("none")), Err(FrameError::NotFound { .. })));
    drop(create(&t.path().join("trajectory.gsd"), "empty").unwrap());
    assert!(matches!(TrajectoryReader::open(t.path()), Err(FrameError::NoFrames { .. })));
}
