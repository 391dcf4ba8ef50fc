//! The "hoomd" schema (doc/schema-hoomd.rst, version 1.4): one simulation frame of particles
//! with logged per-particle and scalar quantities.

use crate::error::{GsdError, Result};
use crate::reader::GsdReader;
use crate::types::{GsdScalar, GsdType};
use crate::writer::GsdWriter;

/// Schema name written to the header.
pub const SCHEMA: &str = "hoomd";
/// Schema version we write (major, minor).
pub const SCHEMA_VERSION: (u16, u16) = (1, 4);
/// [`read_frame`] fills an absent per-particle array with the schema default only while
/// N ≤ file size / this: memory stays within a few times the file's size.
pub const DEFAULT_BYTES_PER_PARTICLE: u64 = 4;

/// Logged data: an `N×m` array (`data.len() == N·m`) of one element type, or text.
#[derive(Debug, Clone, PartialEq)]
pub enum LogArray {
    U8 {
        m: u32,
        data: Vec<u8>,
    },
    U16 {
        m: u32,
        data: Vec<u16>,
    },
    U32 {
        m: u32,
        data: Vec<u32>,
    },
    U64 {
        m: u32,
        data: Vec<u64>,
    },
    I8 {
        m: u32,
        data: Vec<i8>,
    },
    I16 {
        m: u32,
        data: Vec<i16>,
    },
    I32 {
        m: u32,
        data: Vec<i32>,
    },
    I64 {
        m: u32,
        data: Vec<i64>,
    },
    F32 {
        m: u32,
        data: Vec<f32>,
    },
    F64 {
        m: u32,
        data: Vec<f64>,
    },
    /// A `char` chunk (scalar logs only).
    Text(String),
}

macro_rules! each_numeric {
    ($self:expr, $m:ident, $d:ident => $body:expr, $text:ident => $tbody:expr) => {
        match $self {
            LogArray::U8 { m: $m, data: $d } => $body,
            LogArray::U16 { m: $m, data: $d } => $body,
            LogArray::U32 { m: $m, data: $d } => $body,
            LogArray::U64 { m: $m, data: $d } => $body,
            LogArray::I8 { m: $m, data: $d } => $body,
            LogArray::I16 { m: $m, data: $d } => $body,
            LogArray::I32 { m: $m, data: $d } => $body,
            LogArray::I64 { m: $m, data: $d } => $body,
            LogArray::F32 { m: $m, data: $d } => $body,
            LogArray::F64 { m: $m, data: $d } => $body,
            LogArray::Text($text) => $tbody,
        }
    };
}

impl LogArray {
    /// Columns (1 for text).
    pub fn m(&self) -> u32 {
        each_numeric!(self, m, _d => *m, _t => 1)
    }
    /// Number of elements (bytes for text).
    pub fn len(&self) -> usize {
        each_numeric!(self, _m, d => d.len(), t => t.len())
    }
    /// True when there are no elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Rows `len / m`.
    pub fn rows(&self) -> u64 {
        each_numeric!(self, m, d => if *m == 0 { 0 } else { (d.len() / *m as usize) as u64 }, _t => 1)
    }

    fn write(&self, w: &mut GsdWriter, name: &str) -> Result<()> {
        each_numeric!(self, m, d => {
            let rows = if *m == 0 { 0 } else { d.len() as u64 / *m as u64 };
            w.write_chunk(name, rows, *m, d)
        }, t => w.write_chars(name, t))
    }

    fn read(r: &GsdReader, frame: u64, name: &str) -> Result<Option<LogArray>> {
        let Some(ci) = r.find_chunk(frame, name) else { return Ok(None) };
        fn get<T: GsdScalar>(r: &GsdReader, f: u64, n: &str) -> Result<Vec<T>> {
            Ok(r.read_chunk::<T>(f, n)?.unwrap_or_default())
        }
        let m = ci.m;
        Ok(Some(match ci.ty {
            GsdType::U8 => LogArray::U8 { m, data: get(r, frame, name)? },
            GsdType::U16 => LogArray::U16 { m, data: get(r, frame, name)? },
            GsdType::U32 => LogArray::U32 { m, data: get(r, frame, name)? },
            GsdType::U64 => LogArray::U64 { m, data: get(r, frame, name)? },
            GsdType::I8 => LogArray::I8 { m, data: get(r, frame, name)? },
            GsdType::I16 => LogArray::I16 { m, data: get(r, frame, name)? },
            GsdType::I32 => LogArray::I32 { m, data: get(r, frame, name)? },
            GsdType::I64 => LogArray::I64 { m, data: get(r, frame, name)? },
            GsdType::F32 => LogArray::F32 { m, data: get(r, frame, name)? },
            GsdType::F64 => LogArray::F64 { m, data: get(r, frame, name)? },
            GsdType::Char => LogArray::Text(r.read_chars(frame, name)?.unwrap_or_default()),
        }))
    }
}

/// One frame of the hoomd schema as colony uses it (2D rods as oriented particles).
#[derive(Debug, Clone, PartialEq)]
pub struct HoomdFrame {
    /// `configuration/step`.
    pub step: u64,
    /// `configuration/box`: `[Lx, Ly, Lz, xy, xz, yz]` (2D: Lz = 0).
    pub box_: [f32; 6],
    /// `configuration/dimensions` (2 or 3).
    pub dimensions: u8,
    /// `particles/types`: type names, indexed by `typeid`.
    pub types: Vec<String>,
    /// `particles/typeid`, one per particle.
    pub typeid: Vec<u32>,
    /// `particles/position`.
    pub position: Vec<[f32; 3]>,
    /// `particles/orientation`: quaternions `(w, x, y, z)`; a rod at angle θ about z is
    /// `(cos θ/2, 0, 0, sin θ/2)`.
    pub orientation: Vec<[f32; 4]>,
    /// `particles/diameter`.
    pub diameter: Vec<f32>,
    /// `log/particles/NAME` (NAME without the prefix), `N` rows each.
    pub log_particles: Vec<(String, LogArray)>,
    /// `log/NAME` (NAME without the prefix): scalars, vectors, text.
    pub log_scalars: Vec<(String, LogArray)>,
}

impl Default for HoomdFrame {
    /// The schema defaults: step 0, box [1,1,1,0,0,0], 3 dimensions, types ["A"], no particles.
    fn default() -> Self {
        HoomdFrame {
            step: 0,
            box_: [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
            dimensions: 3,
            types: vec!["A".to_string()],
            typeid: Vec::new(),
            position: Vec::new(),
            orientation: Vec::new(),
            diameter: Vec::new(),
            log_particles: Vec::new(),
            log_scalars: Vec::new(),
        }
    }
}

impl HoomdFrame {
    /// Number of particles `N`.
    pub fn n(&self) -> usize {
        self.position.len()
    }
}

fn schema_err(w: &GsdWriter, what: String) -> GsdError {
    GsdError::Schema { path: w.path().to_path_buf(), what }
}

/// Write `f` as the next frame and end it. All per-particle chunks and every log chunk are
/// written in every frame (N changes between frames); `particles/types` when `first_frame` or
/// when the file has no frame yet. Fails (writing nothing) when array lengths disagree with N,
/// a typeid is out of range, or a log chunk is new after frame 0 (the schema forbids it).
pub fn write_frame(w: &mut GsdWriter, f: &HoomdFrame, first_frame: bool) -> Result<()> {
    let n = f.n();
    for (what, len) in
        [("typeid", f.typeid.len()), ("orientation", f.orientation.len()), ("diameter", f.diameter.len())]
    {
        if len != n {
            return Err(schema_err(w, format!("particles/{what} has {len} rows, position has N = {n}")));
        }
    }
    if n > u32::MAX as usize {
        return Err(schema_err(w, format!("N = {n} does not fit particles/N (u32)")));
    }
    if let Some(&t) = f.typeid.iter().find(|&&t| t as usize >= f.types.len()) {
        return Err(schema_err(w, format!("typeid {t} but only {} types", f.types.len())));
    }
    let logs = f
        .log_particles
        .iter()
        .map(|(k, v)| (format!("log/particles/{k}"), v, true))
        .chain(f.log_scalars.iter().map(|(k, v)| (format!("log/{k}"), v, false)));
    let logs: Vec<_> = logs.collect();
    for (name, v, per_particle) in &logs {
        if *per_particle && (matches!(v, LogArray::Text(_)) || v.m() == 0 || v.len() != n * v.m() as usize) {
            return Err(schema_err(
                w,
                format!("{name} must be N x M numeric with N = {n}, has {} values, M = {}", v.len(), v.m()),
            ));
        }
        if !*per_particle && v.m() == 0 {
            return Err(schema_err(w, format!("{name}: M must be at least 1")));
        }
        if w.frame_count() > 0 && !w.frame0_has(name) {
            return Err(schema_err(w, format!("{name} is not in frame 0; every log chunk must exist in frame 0")));
        }
    }
    let flat = |v: &[[f32; 3]]| v.iter().flatten().copied().collect::<Vec<f32>>();
    w.write_chunk("configuration/step", 1, 1, &[f.step])?;
    w.write_chunk("configuration/dimensions", 1, 1, &[f.dimensions])?;
    w.write_chunk("configuration/box", 6, 1, &f.box_)?;
    w.write_chunk("particles/N", 1, 1, &[n as u32])?;
    if first_frame || w.frame_count() == 0 {
        w.write_strings("particles/types", &f.types)?;
    }
    w.write_chunk("particles/typeid", n as u64, 1, &f.typeid)?;
    w.write_chunk("particles/position", n as u64, 3, &flat(&f.position))?;
    let q: Vec<f32> = f.orientation.iter().flatten().copied().collect();
    w.write_chunk("particles/orientation", n as u64, 4, &q)?;
    w.write_chunk("particles/diameter", n as u64, 1, &f.diameter)?;
    for (name, v, _) in &logs {
        v.write(w, name)?;
    }
    w.end_frame()
}

/// Read frame `frame` with the schema's fallback: a chunk absent from `frame` is taken from
/// frame 0 when allowed (configuration, types, scalar logs always; per-particle chunks and
/// `log/particles/*` only when frame 0 has the same N), else the schema default.
pub fn read_frame(r: &GsdReader, frame: u64) -> Result<HoomdFrame> {
    if frame >= r.frame_count() {
        return Err(GsdError::FrameOutOfRange { path: r.path().to_path_buf(), frame, count: r.frame_count() });
    }
    let bad = |what: String| GsdError::Schema { path: r.path().to_path_buf(), what };
    // (frame this chunk comes from) — the frame itself, else frame 0, else none.
    let src = |name: &str| -> Option<u64> {
        if r.find_chunk(frame, name).is_some() {
            Some(frame)
        } else if r.find_chunk(0, name).is_some() {
            Some(0)
        } else {
            None
        }
    };
    let d = HoomdFrame::default();
    let mut out = HoomdFrame { log_particles: Vec::new(), log_scalars: Vec::new(), ..d.clone() };
    if let Some(f) = src("configuration/step") {
        out.step = one::<u64>(r, f, "configuration/step")?;
    }
    if let Some(f) = src("configuration/dimensions") {
        out.dimensions = one::<u8>(r, f, "configuration/dimensions")?;
    }
    if let Some(f) = src("configuration/box") {
        let v = read_floats(r, f, "configuration/box")?;
        out.box_ =
            v.try_into().map_err(|v: Vec<f32>| bad(format!("configuration/box has {} values, expected 6", v.len())))?;
    }
    let n_of = |f: u64| -> Result<u64> {
        Ok(if r.find_chunk(f, "particles/N").is_some() { one::<u32>(r, f, "particles/N")? as u64 } else { 0 })
    };
    let n = match src("particles/N") {
        Some(f) => n_of(f)?,
        None => 0,
    };
    let n0 = n_of(0)?;
    if let Some(f) = src("particles/types") {
        out.types = r.read_strings(f, "particles/types")?.unwrap_or_default();
    }
    // Per-particle chunk: this frame, else frame 0 when N matches, else default.
    let per_particle = |name: &str, m: u32| -> Result<Option<u64>> {
        let f = if r.find_chunk(frame, name).is_some() {
            frame
        } else if n0 == n && r.find_chunk(0, name).is_some() {
            0
        } else {
            return Ok(None);
        };
        let ci = r.find_chunk(f, name).expect("found");
        if ci.n != n || ci.m != m {
            return Err(bad(format!("{name} in frame {f} is {}x{}, expected {n}x{m}", ci.n, ci.m)));
        }
        Ok(Some(f))
    };
    let n_us = n as usize;
    // A per-particle array absent from the file takes the schema default, N rows. N is one
    // u32 that no data backs, so a 5 kB file claiming N = 4,294,967,295 would allocate
    // 17 GB per array: defaults are filled only for an N the file could hold at 4 bytes per
    // particle (the smallest per-particle chunk a frame of positions has beside it).
    let default_rows = |name: &str| -> Result<usize> {
        if n > r.file_size() / DEFAULT_BYTES_PER_PARTICLE {
            return Err(bad(format!(
                "particles/N = {n} in frame {frame}, but {name} is absent and the file ({} bytes) could not hold \
                 {DEFAULT_BYTES_PER_PARTICLE} bytes per particle",
                r.file_size()
            )));
        }
        Ok(n_us)
    };
    out.typeid = match per_particle("particles/typeid", 1)? {
        Some(f) => read_typed::<u32>(r, f, "particles/typeid")?,
        None => vec![0; default_rows("particles/typeid")?],
    };
    out.position = match per_particle("particles/position", 3)? {
        Some(f) => read_floats(r, f, "particles/position")?.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        None => vec![[0.0; 3]; default_rows("particles/position")?],
    };
    out.orientation = match per_particle("particles/orientation", 4)? {
        Some(f) => {
            read_floats(r, f, "particles/orientation")?.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect()
        }
        None => vec![[1.0, 0.0, 0.0, 0.0]; default_rows("particles/orientation")?],
    };
    out.diameter = match per_particle("particles/diameter", 1)? {
        Some(f) => read_floats(r, f, "particles/diameter")?,
        None => vec![1.0; default_rows("particles/diameter")?],
    };
    for name in r.chunk_names() {
        if let Some(short) = name.strip_prefix("log/particles/") {
            let f = if r.find_chunk(frame, name).is_some() {
                frame
            } else if r.find_chunk(0, name).is_some_and(|c| c.n == n) {
                0
            } else {
                continue;
            };
            if let Some(v) = LogArray::read(r, f, name)? {
                out.log_particles.push((short.to_string(), v));
            }
        } else if let Some(short) = name.strip_prefix("log/") {
            if let Some(f) = src(name) {
                if let Some(v) = LogArray::read(r, f, name)? {
                    out.log_scalars.push((short.to_string(), v));
                }
            }
        }
    }
    Ok(out)
}

/// Float chunks may be f32 (HOOMD) or f64 (gsd >= 4 keeps float64 input); both become f32.
fn read_floats(r: &GsdReader, f: u64, name: &str) -> Result<Vec<f32>> {
    match r.find_chunk(f, name).map(|c| c.ty) {
        Some(GsdType::F64) => Ok(read_typed::<f64>(r, f, name)?.into_iter().map(|x| x as f32).collect()),
        _ => read_typed::<f32>(r, f, name),
    }
}

fn read_typed<T: GsdScalar>(r: &GsdReader, f: u64, name: &str) -> Result<Vec<T>> {
    Ok(r.read_chunk::<T>(f, name)?.unwrap_or_default())
}

fn one<T: GsdScalar>(r: &GsdReader, f: u64, name: &str) -> Result<T> {
    let v = read_typed::<T>(r, f, name)?;
    v.first().copied().ok_or_else(|| GsdError::Schema {
        path: r.path().to_path_buf(),
        what: format!("{name} in frame {f} is empty, expected 1 value"),
    })
}
