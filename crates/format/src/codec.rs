//! [`CellFrame`] ⇄ hoomd GSD frame (docs/OUTPUT.md).
//!
//! | GSD chunk | column |
//! |---|---|
//! | `configuration/step` | [`CellFrame::step`] |
//! | `configuration/box` | written: a square centred on the origin holding every rod with a margin of d0, rounded up to a whole l0 (so it changes only occasionally) |
//! | `particles/types`, `typeid` | [`CellFrame::strain_names`], [`CellFrame::strain`]; without them (a run without a strain table) one type, `rod`, and every typeid 0 (read back as `None`) |
//! | `particles/position` (N×3 f32) | x, y (z = 0) |
//! | `particles/orientation` (N×4 f32, quaternion (w, x, y, z)) | θ: a rotation by θ about z is (cos θ/2, 0, 0, sin θ/2), read back as θ = 2·atan2(z, w) |
//! | `particles/diameter` (N f32) | d0, the same for every rod |
//! | `log/particles/length` (N f32, required) | length |
//! | `log/particles/cell_id` (N i64) | cell_id |
//! | `log/particles/parent_id` (N i64, −1 = founder) | parent_id |
//! | `log/particles/generation` (N i32) | generation |
//! | `log/particles/growth_rate` (N f32) | growth_rate |
//! | `log/particles/velocity` (N×2 f32) | velocity |
//! | `log/particles/angular_velocity` (N f32) | angular_velocity |
//! | `log/time` (f64 scalar) | time |
//!
//! Positions, lengths and rates are stored as f32 (the schema's types) and widened as they
//! are on read; the diameter is read back as the shortest decimal that round-trips its f32
//! (0.1f32 becomes 0.1, not 0.10000000149), because every length scale of the analysis
//! derives from it. Reading checks every value: non-finite numbers, non-positive lengths or
//! diameters, unequal diameters, missing or misshapen chunks are a [`FrameError`].

use crate::error::FrameError;
use crate::frame::CellFrame;
use colony_gsd::hoomd::{HoomdFrame, LogArray};
use std::path::Path;

/// The one particle type of a frame without strains.
pub const ROD_TYPE: &str = "rod";

/// The hoomd frame of `f`. Every optional column that is `Some` is written.
pub fn encode(f: &CellFrame) -> HoomdFrame {
    let n = f.len();
    let d0 = f.diameter;
    let mut extent: f64 = 0.0;
    for i in 0..n {
        extent = extent.max(f.x[i].abs().max(f.y[i].abs()) + 0.5 * f.length[i] + d0);
    }
    let l = (2.0 * extent + 1.0).ceil() as f32;
    let f32s = |v: &[f64]| LogArray::F32 { m: 1, data: v.iter().map(|&x| x as f32).collect() };
    let mut log = vec![("length".to_string(), f32s(&f.length))];
    if let Some(v) = &f.cell_id {
        log.push(("cell_id".into(), LogArray::I64 { m: 1, data: v.iter().map(|&x| x as i64).collect() }));
    }
    if let Some(v) = &f.parent_id {
        log.push((
            "parent_id".into(),
            LogArray::I64 { m: 1, data: v.iter().map(|p| p.map_or(-1, |p| p as i64)).collect() },
        ));
    }
    if let Some(v) = &f.generation {
        log.push(("generation".into(), LogArray::I32 { m: 1, data: v.iter().map(|&g| g as i32).collect() }));
    }
    if let Some(v) = &f.growth_rate {
        log.push(("growth_rate".into(), f32s(v)));
    }
    if let Some(v) = &f.velocity {
        log.push((
            "velocity".into(),
            LogArray::F32 { m: 2, data: v.iter().flat_map(|&[a, b]| [a as f32, b as f32]).collect() },
        ));
    }
    if let Some(v) = &f.angular_velocity {
        log.push(("angular_velocity".into(), f32s(v)));
    }
    let (types, typeid) = match (&f.strain, &f.strain_names) {
        (Some(s), Some(names)) => (names.clone(), s.clone()),
        _ => (vec![ROD_TYPE.to_string()], vec![0; n]),
    };
    HoomdFrame {
        step: f.step,
        box_: [l, l, 0.0, 0.0, 0.0, 0.0],
        dimensions: 2,
        types,
        typeid,
        position: (0..n).map(|i| [f.x[i] as f32, f.y[i] as f32, 0.0]).collect(),
        orientation: f
            .theta
            .iter()
            .map(|&t| {
                let (s, c) = (0.5 * t).sin_cos();
                [c as f32, 0.0, 0.0, s as f32]
            })
            .collect(),
        diameter: vec![d0 as f32; n],
        log_particles: log,
        log_scalars: f.time.map(|t| ("time".to_string(), LogArray::F64 { m: 1, data: vec![t] })).into_iter().collect(),
    }
}

/// Reads and checks one hoomd frame; `path` and `frame` only name the source in errors.
pub fn decode(f: &HoomdFrame, path: &Path, frame: u64) -> Result<CellFrame, FrameError> {
    let n = f.n();
    let bad_chunk = |chunk: &'static str, what: String| FrameError::BadChunk { path: path.into(), frame, chunk, what };
    let bad = |chunk: &'static str, particle: usize, what: String| FrameError::BadValue {
        path: path.into(),
        frame,
        chunk,
        particle,
        what,
    };
    let log = |name: &str| f.log_particles.iter().find(|(k, _)| k == name).map(|(_, v)| v);
    let reals_of = |name: &'static str, chunk: &'static str, m: u32| -> Result<Option<Vec<f64>>, FrameError> {
        log(name).map(|v| reals(v, m, n).map_err(|w| bad_chunk(chunk, w))).transpose()
    };
    let ints_of = |name: &'static str, chunk: &'static str| -> Result<Option<Vec<i64>>, FrameError> {
        log(name).map(|v| integers(v, n).map_err(|w| bad_chunk(chunk, w))).transpose()
    };
    let length = reals_of("length", "log/particles/length", 1)?.ok_or(FrameError::MissingChunk {
        path: path.into(),
        frame,
        chunk: "log/particles/length",
    })?;
    let velocity = reals_of("velocity", "log/particles/velocity", 2)?;
    let omega = reals_of("angular_velocity", "log/particles/angular_velocity", 1)?;
    let growth = reals_of("growth_rate", "log/particles/growth_rate", 1)?;
    let ids = ints_of("cell_id", "log/particles/cell_id")?;
    let parents = ints_of("parent_id", "log/particles/parent_id")?;
    let generations = ints_of("generation", "log/particles/generation")?;
    let diameter = match f.diameter.first() {
        None => f64::NAN,
        Some(&d0) => {
            if let Some(i) = f.diameter.iter().position(|&d| d != d0) {
                return Err(bad(
                    "particles/diameter",
                    i,
                    format!("{} differs from {d0} (particle 0); the analysis needs one rod diameter", f.diameter[i]),
                ));
            }
            if !(d0.is_finite() && d0 > 0.0) {
                return Err(bad("particles/diameter", 0, format!("{d0} must be finite and > 0")));
            }
            // Shortest decimal that round-trips the f32, read as f64: 0.1f32 → 0.1.
            d0.to_string().parse::<f64>().expect("a finite f32 prints as a number")
        }
    };
    let time = match f.log_scalars.iter().find(|(k, _)| k == "time") {
        Some((_, v)) => {
            let t = reals(v, 1, 1).map_err(|w| bad_chunk("log/time", w))?[0];
            if !t.is_finite() {
                return Err(bad_chunk("log/time", format!("{t} is not finite")));
            }
            Some(t)
        }
        None => None,
    };
    let mut out = CellFrame { step: f.step, time, diameter, ..CellFrame::default() };
    out.x.reserve(n);
    out.y.reserve(n);
    out.theta.reserve(n);
    for (i, &l) in length.iter().enumerate() {
        let [x, y, _] = f.position[i];
        let [w, _, _, z] = f.orientation[i];
        let (x, y) = (x as f64, y as f64);
        if !(x.is_finite() && y.is_finite()) {
            return Err(bad("particles/position", i, format!("({x}, {y}) is not finite")));
        }
        if !(w.is_finite() && z.is_finite()) || (w == 0.0 && z == 0.0) {
            return Err(bad("particles/orientation", i, format!("(w, z) = ({w}, {z}) is not a rotation about z")));
        }
        if !(l.is_finite() && l > 0.0) {
            return Err(bad("log/particles/length", i, format!("{l} must be finite and > 0")));
        }
        out.x.push(x);
        out.y.push(y);
        out.theta.push(2.0 * (z as f64).atan2(w as f64));
    }
    out.length = length;
    let finite = |v: &[f64], chunk: &'static str, m: usize| -> Result<(), FrameError> {
        match v.iter().position(|x| !x.is_finite()) {
            Some(k) => Err(bad(chunk, k / m, format!("{} is not finite", v[k]))),
            None => Ok(()),
        }
    };
    if let Some(v) = velocity {
        if let Some(i) = (0..n).find(|&i| !(v[2 * i].is_finite() && v[2 * i + 1].is_finite())) {
            return Err(bad("log/particles/velocity", i, format!("({}, {}) is not finite", v[2 * i], v[2 * i + 1])));
        }
        out.velocity = Some((0..n).map(|i| [v[2 * i], v[2 * i + 1]]).collect());
    }
    if let Some(v) = omega {
        finite(&v, "log/particles/angular_velocity", 1)?;
        out.angular_velocity = Some(v);
    }
    if let Some(v) = growth {
        finite(&v, "log/particles/growth_rate", 1)?;
        out.growth_rate = Some(v);
    }
    if let Some(v) = ids {
        let ids = v.iter().enumerate().map(|(i, &id)| {
            u64::try_from(id).map_err(|_| bad("log/particles/cell_id", i, format!("{id} is negative")))
        });
        out.cell_id = Some(ids.collect::<Result<_, _>>()?);
    }
    if let Some(v) = parents {
        let parents = v.iter().enumerate().map(|(i, &p)| match p {
            -1 => Ok(None),
            p => u64::try_from(p)
                .map(Some)
                .map_err(|_| bad("log/particles/parent_id", i, format!("{p} is neither -1 nor a cell id"))),
        });
        out.parent_id = Some(parents.collect::<Result<_, _>>()?);
    }
    if let Some(v) = generations {
        let gens = v.iter().enumerate().map(|(i, &g)| {
            u32::try_from(g)
                .map_err(|_| bad("log/particles/generation", i, format!("{g} is not a generation (0 … 2³²−1)")))
        });
        out.generation = Some(gens.collect::<Result<_, _>>()?);
    }
    // one type `rod` is a frame without strains; any other type list names the strains
    if f.types != [ROD_TYPE] {
        if let Some(i) = f.typeid.iter().position(|&t| t as usize >= f.types.len()) {
            return Err(bad(
                "particles/typeid",
                i,
                format!("{} but particles/types names only {} types", f.typeid[i], f.types.len()),
            ));
        }
        out.strain = Some(f.typeid.clone());
        out.strain_names = Some(f.types.clone());
    }
    Ok(out)
}

/// A numeric log array as f64, checking that it is `n` rows of `m` columns.
fn reals(v: &LogArray, m: u32, n: usize) -> Result<Vec<f64>, String> {
    let out: Vec<f64> = match v {
        LogArray::F32 { data, .. } => data.iter().map(|&x| x as f64).collect(),
        LogArray::F64 { data, .. } => data.clone(),
        LogArray::Text(_) => return Err("is text, expected numbers".into()),
        other => integers(other, other.rows() as usize)?.into_iter().map(|x| x as f64).collect(),
    };
    if v.m() != m || out.len() != n * m as usize {
        return Err(format!("has {} values in {} columns, expected {n} rows × {m}", out.len(), v.m()));
    }
    Ok(out)
}

/// An integer log array (one column) as i64.
fn integers(v: &LogArray, n: usize) -> Result<Vec<i64>, String> {
    let out: Vec<i64> = match v {
        LogArray::I64 { data, .. } => data.clone(),
        LogArray::I32 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::I16 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::I8 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::U32 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::U16 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::U8 { data, .. } => data.iter().map(|&x| x as i64).collect(),
        LogArray::U64 { data, .. } => data
            .iter()
            .map(|&x| i64::try_from(x).map_err(|_| format!("value {x} is too large")))
            .collect::<Result<_, _>>()?,
        _ => return Err("has a non-integer type, expected integers".into()),
    };
    if v.m() != 1 || out.len() != n {
        return Err(format!("has {} values in {} columns, expected {n} rows × 1", out.len(), v.m()));
    }
    Ok(out)
}
