//! Initial conditions: one rod, an isolated ±1/2 defect, or a user's CSV.
//!
//! Founders are of the first strain unless a CSV's `strain` column says otherwise; their
//! lengths are in units of that strain's division length where the condition draws them
//! (one rod of half the division length; a patch of lengths in [L/2, L)).

use crate::colony::{LineageRecord, State};
use crate::growth::strain_growth_rate;
use crate::params::{InitialKind, Params};
use crate::rng::{uniform, Purpose};
use crate::strain::Traits;
use colony_geometry::closest_points_segment_segment;
use std::path::Path;

/// A problem with the initial condition.
#[derive(Debug, thiserror::Error)]
pub enum InitialError {
    #[error("cannot read initial CSV {path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("{path}:{line}: {message}")]
    Csv { path: String, line: usize, message: String },
    #[error(
        "initial rods overlap: rods on lines {a} and {b} of {path} overlap by {overlap:.3e} (more than max_overlap·d0)"
    )]
    Overlap { path: String, a: usize, b: usize, overlap: f64 },
    #[error(
        "invalid value for `defect_radius`: {radius} (initial = {kind} places no rod in the disk: each rod lies \
         wholly inside it and is at least d0 = {d0} l0 long, with lengths drawn in [l0/2, l0); raise \
         defect_radius, or aspect_ratio where d0 is close to l0)"
    )]
    EmptyPatch { kind: &'static str, radius: f64, d0: f64 },
    #[error(
        "invalid value for `walls[{wall}]`: it overlaps initial rod {rod} (at x = {x}, y = {y}) by {overlap:.3e} l0 \
         (expected walls clear of every initial rod: d0/2 from its backbone)"
    )]
    Wall { wall: u32, rod: usize, x: f64, y: f64, overlap: f64 },
    #[error(
        "invalid value for `walls[{wall}]`: the initial rods lie on both sides of this line ({ahead} on one, {behind} on the \
         other or on it; expected every founder's centre on one side: a line keeps the rods on one side — use a segment \
         for a barrier touched from both)"
    )]
    SplitByLine { wall: u32, ahead: usize, behind: usize },
    #[error(
        "invalid value for `outflow`: initial rod {index} (0-based, in the order given; centre ({x}, {y})) lies outside the outflow box \
         {bounds} and would be removed at the first step (expected a box holding every initial rod's centre)"
    )]
    OutsideOutflow { index: usize, x: f64, y: f64, bounds: String },
}

/// A rod given by an initial condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialRod {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub length: f64,
}

/// Build the founders' state for the configured initial condition.
pub fn initial_state(p: &Params) -> Result<State, InitialError> {
    let traits = p.traits();
    // half the first strain's division length: 0.5 (= 0.5 × 1.0 exactly) without a table
    let single = 0.5 * traits.division_length[0];
    let (rods, strains) = match p.initial {
        InitialKind::Single => (vec![InitialRod { x: 0.0, y: 0.0, theta: 0.0, length: single }], vec![0]),
        InitialKind::PlusHalfDefect => of_first_strain(defect_patch(p, 0.5)),
        InitialKind::MinusHalfDefect => of_first_strain(defect_patch(p, -0.5)),
        InitialKind::Csv => read_founders_csv(p.initial_csv.as_deref().expect("validated"), p)?,
    };
    // an empty colony would write empty frames until max_time (a CSV without rods is refused
    // by read_rods_csv, naming the file)
    if rods.is_empty() {
        let kind = if p.initial == InitialKind::PlusHalfDefect { "plus-half-defect" } else { "minus-half-defect" };
        return Err(InitialError::EmptyPatch { kind, radius: p.defect_radius, d0: p.diameter() });
    }
    clear_of_walls(&rods, p)?;
    if let Some(o) = &p.outflow {
        if let Some(index) = rods.iter().position(|r| !o.contains(r.x, r.y)) {
            let side = |s: Option<f64>| s.map_or("·".to_string(), |v| v.to_string());
            let bounds =
                format!("x ∈ [{}, {}], y ∈ [{}, {}]", side(o.x_min), side(o.x_max), side(o.y_min), side(o.y_max));
            let r = rods[index];
            return Err(InitialError::OutsideOutflow { index, x: r.x, y: r.y, bounds });
        }
    }
    Ok(state_of_strains(&rods, &strains, &traits, p.seed))
}

/// Every initial rod clear of every wall (no overlap at all: a rod born inside a wall, or
/// across it, would be pushed out on either side).
fn clear_of_walls(rods: &[InitialRod], p: &Params) -> Result<(), InitialError> {
    if p.walls.is_empty() {
        return Ok(());
    }
    let centres: Vec<[f64; 2]> = rods.iter().map(|r| [r.x, r.y]).collect();
    let walls = crate::walls::WallSet::facing(&p.walls, &centres);
    if let Some((wall, ahead, behind)) = walls.split_by_a_line(&centres) {
        return Err(InitialError::SplitByLine { wall, ahead, behind });
    }
    let law = crate::contact::ContactLaw::of(p);
    for (k, r) in rods.iter().enumerate() {
        let g = crate::contact::RodGeom::new(r.x, r.y, r.theta, r.length, law.d0);
        let t = walls.cell_term(&g, law);
        if t.touching() {
            return Err(InitialError::Wall { wall: t.wall, rod: k, x: r.x, y: r.y, overlap: t.overlap });
        }
        // a rod wholly inside a polygon touches none of its edges: its centre tells
        for (w, wall) in p.walls.iter().enumerate() {
            if let crate::walls::Wall::Polygon { points } = wall {
                if crate::walls::inside_polygon([r.x, r.y], points) {
                    return Err(InitialError::Wall { wall: w as u32, rod: k, x: r.x, y: r.y, overlap: f64::INFINITY });
                }
            }
        }
    }
    Ok(())
}

fn of_first_strain(rods: Vec<InitialRod>) -> (Vec<InitialRod>, Vec<u32>) {
    let n = rods.len();
    (rods, vec![0; n])
}

/// Founders at time 0 of the one strain of a run without a strain table, ids in the given order.
pub fn state_from_rods(rods: &[InitialRod], seed: u64) -> State {
    state_of_strains(rods, &vec![0; rods.len()], &Traits::of(&[]), seed)
}

/// Founders at time 0, rod k of strain `strains[k]` (an index into `traits`), ids in the given
/// order.
pub fn state_of_strains(rods: &[InitialRod], strains: &[u32], traits: &Traits, seed: u64) -> State {
    assert_eq!(rods.len(), strains.len(), "one strain per founder");
    let mut s = State::default();
    for (i, (r, &strain)) in rods.iter().zip(strains).enumerate() {
        let id = i as u64;
        let g = strain_growth_rate(seed, id, traits.growth_factor[strain as usize]);
        s.lineage.push(LineageRecord {
            id,
            parent: None,
            birth_time: 0.0,
            division_time: None,
            generation: 0,
            growth_rate: g,
            strain,
            removal: None,
        });
        s.colony.push_of_strain(r.x, r.y, r.theta, r.length, g, id, strain);
    }
    s
}

/// A disk of radius R of non-overlapping rods with θ = k·φ (k = ±1/2) about the origin.
///
/// Rods of length U[l0/2, l0) (or 3/4, 1/2, 1/4 of it when the full rod does not fit) are placed greedily at candidate centres on a
/// square lattice of spacing d0/2, visited in a seeded random order; a
/// candidate is kept if its rod lies inside the disk and touches no rod kept
/// before. This gives a dense, disordered packing that follows the director
/// field exactly at every rod's centre.
pub fn defect_patch(p: &Params, k: f64) -> Vec<InitialRod> {
    let d0 = p.diameter();
    let division_length = p.traits().division_length[0];
    let r_disk = p.defect_radius;
    let step = 0.5 * d0;
    let m = (r_disk / step).ceil() as i64;
    let mut cands: Vec<(u64, f64, f64)> = Vec::new();
    let mut idx = 0u64;
    for iy in -m..=m {
        for ix in -m..=m {
            let (x, y) = (ix as f64 * step, iy as f64 * step);
            idx += 1;
            if x * x + y * y < r_disk * r_disk {
                cands.push((crate::rng::random_u64(p.seed, idx, Purpose::Initial, 0), x, y));
            }
        }
    }
    cands.sort_unstable_by_key(|c| c.0);
    // uniform grid for overlap checks, bin size l0 + d0
    let w = 1.0 + d0;
    let nb = ((2.0 * r_disk + 2.0) / w).ceil() as usize + 1;
    let off = r_disk + 1.0;
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); nb * nb];
    let mut rods: Vec<InitialRod> = Vec::new();
    let fits = |rods: &[InitialRod], grid: &[Vec<usize>], x: f64, y: f64, theta: f64, length: f64| -> bool {
        let half = 0.5 * (length - d0).max(0.0);
        let (s, c) = theta.sin_cos();
        // whole rod inside the disk
        let far =
            ((x.abs() + half * c.abs() + 0.5 * d0).powi(2) + (y.abs() + half * s.abs() + 0.5 * d0).powi(2)).sqrt();
        if far > r_disk {
            return false;
        }
        let bx = (((x + off) / w) as usize).min(nb - 1);
        let by = (((y + off) / w) as usize).min(nb - 1);
        for gy in by.saturating_sub(1)..=(by + 1).min(nb - 1) {
            for gx in bx.saturating_sub(1)..=(bx + 1).min(nb - 1) {
                for &j in &grid[gy * nb + gx] {
                    let o: &InitialRod = &rods[j];
                    let oh = 0.5 * (o.length - d0).max(0.0);
                    let cp = closest_points_segment_segment(
                        [x, y],
                        [c, s],
                        half,
                        [o.x, o.y],
                        [o.theta.cos(), o.theta.sin()],
                        oh,
                    );
                    if cp.dist2 < d0 * d0 {
                        return false;
                    }
                }
            }
        }
        true
    };
    for (n, &(key, x, y)) in cands.iter().enumerate() {
        let phi = y.atan2(x);
        let theta = k * phi;
        // in units of the first strain's division length (× 1.0, bit for bit, without a table)
        let drawn = (0.5 + 0.5 * uniform(p.seed, key ^ n as u64, Purpose::Initial, 1)) * division_length;
        // try the drawn length, then shorter ones: the greedy packing fills gaps better
        let mut placed = None;
        for length in [drawn, 0.75 * drawn, 0.5 * drawn, 0.25 * drawn] {
            if length < d0 {
                break;
            }
            if fits(&rods, &grid, x, y, theta, length) {
                placed = Some(length);
                break;
            }
        }
        if let Some(length) = placed {
            let bx = (((x + off) / w) as usize).min(nb - 1);
            let by = (((y + off) / w) as usize).min(nb - 1);
            grid[by * nb + bx].push(rods.len());
            rods.push(InitialRod { x, y, theta, length });
        }
    }
    rods
}

/// Read rods from a CSV with a header naming the columns x, y, theta, length (any order).
pub fn read_rods_csv(path: &Path, p: &Params) -> Result<Vec<InitialRod>, InitialError> {
    Ok(read_founders_csv(path, p)?.0)
}

/// The columns of an initial CSV: four required, `strain` optional.
const CSV_COLUMNS: [&str; 5] = ["x", "y", "theta", "length", "strain"];

/// Read rods and their strains from a CSV with a header naming the columns x, y, theta, length
/// and optionally strain (a name of the strain table, or its index; without the column every
/// rod is of the first strain).
pub fn read_founders_csv(path: &Path, p: &Params) -> Result<(Vec<InitialRod>, Vec<u32>), InitialError> {
    let ps = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| InitialError::Io { path: ps.clone(), source: e })?;
    let err = |line: usize, message: String| InitialError::Csv { path: ps.clone(), line, message };
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (hl, header) = lines.next().ok_or_else(|| err(1, "empty file (expected a header x,y,theta,length)".into()))?;
    let names: Vec<String> = header.split(',').map(|s| s.trim().to_ascii_lowercase()).collect();
    let mut col = [usize::MAX; 4];
    for (k, want) in CSV_COLUMNS[..4].iter().enumerate() {
        col[k] = names
            .iter()
            .position(|n| n == want)
            .ok_or_else(|| err(hl + 1, format!("missing column `{want}` (header must name x, y, theta, length)")))?;
    }
    if let Some(extra) = names.iter().find(|n| !CSV_COLUMNS.contains(&n.as_str())) {
        return Err(err(hl + 1, format!("unknown column `{extra}` (expected only x, y, theta, length, strain)")));
    }
    let strain_col = names.iter().position(|n| n == "strain");
    let strain_names = p.strain_names();
    let traits = p.traits();
    let mut rods = Vec::new();
    let mut strains = Vec::new();
    let mut lineno = Vec::new();
    for (ln, line) in lines {
        let fields: Vec<&str> = line.split(',').map(|s| s.trim()).collect();
        if fields.len() != names.len() {
            return Err(err(ln + 1, format!("expected {} fields, found {}", names.len(), fields.len())));
        }
        let mut v = [0.0; 4];
        for (k, want) in CSV_COLUMNS[..4].iter().enumerate() {
            let s = fields[col[k]];
            let x: f64 = s.parse().map_err(|_| err(ln + 1, format!("column `{want}`: `{s}` is not a number")))?;
            if !x.is_finite() {
                return Err(err(ln + 1, format!("column `{want}`: `{s}` is not finite")));
            }
            v[k] = x;
        }
        let strain = match strain_col {
            None => 0,
            Some(c) => strain_of(fields[c], &strain_names).map_err(|m| err(ln + 1, m))?,
        };
        let division_length = traits.division_length[strain as usize];
        if !(v[3] > 0.0 && v[3] <= division_length) {
            return Err(err(
                ln + 1,
                format!(
                    "column `length`: {} is outside (0, {division_length}] (lengths are in l0; cells of strain `{}` \
                     divide at {division_length})",
                    v[3], strain_names[strain as usize]
                ),
            ));
        }
        rods.push(InitialRod { x: v[0], y: v[1], theta: v[2], length: v[3] });
        strains.push(strain);
        lineno.push(ln + 1);
    }
    if rods.is_empty() {
        return Err(err(hl + 1, "no rods after the header".into()));
    }
    // reject initial overlaps deeper than the failure threshold (brute force is fine for user tables
    // up to a few thousand rods; larger tables use a grid)
    let d0 = p.diameter();
    let lim = p.max_overlap * d0;
    let st = state_of_strains(&rods, &strains, &traits, p.seed);
    let mut c = st.colony.clone();
    let mut vl = crate::neighbor::VerletList::default();
    vl.rebuild(&mut c, d0, 0.0);
    for pr in &vl.pairs {
        let (i, j) = (pr[0] as usize, pr[1] as usize);
        let h = |k: usize| 0.5 * (c.length[k] - d0).max(0.0);
        let cp = closest_points_segment_segment(
            [c.x[i], c.y[i]],
            [c.theta[i].cos(), c.theta[i].sin()],
            h(i),
            [c.x[j], c.y[j]],
            [c.theta[j].cos(), c.theta[j].sin()],
            h(j),
        );
        let ov = d0 - cp.dist2.sqrt();
        if ov > lim {
            let (a, b) = (lineno[c.id[i] as usize], lineno[c.id[j] as usize]);
            return Err(InitialError::Overlap { path: ps.clone(), a: a.min(b), b: a.max(b), overlap: ov });
        }
    }
    Ok((rods, strains))
}

/// The strain index a CSV cell names: an index into the table, or a strain's name (names are
/// never all digits, so the two cannot be confused).
fn strain_of(cell: &str, names: &[String]) -> Result<u32, String> {
    let known = || format!("the strains are {} (or their indices 0…{})", names.join(", "), names.len() - 1);
    if let Ok(k) = cell.parse::<u64>() {
        return if (k as usize) < names.len() {
            Ok(k as u32)
        } else {
            Err(format!("column `strain`: index {k} is no strain ({})", known()))
        };
    }
    names
        .iter()
        .position(|n| n == cell)
        .map(|k| k as u32)
        .ok_or_else(|| format!("column `strain`: `{cell}` is no strain ({})", known()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defect_patch_is_non_overlapping_and_follows_the_director() {
        let p = Params { defect_radius: 2.0, ..Params::default() };
        let d0 = p.diameter();
        for k in [0.5, -0.5] {
            let rods = defect_patch(&p, k);
            assert!(rods.len() > 150, "{}", rods.len());
            // packing: rod area fraction of the disk
            let area: f64 = rods.iter().map(|r| (r.length - d0) * d0 + std::f64::consts::PI * d0 * d0 / 4.0).sum();
            let frac = area / (std::f64::consts::PI * 4.0);
            assert!(frac > 0.5, "packing fraction {frac}"); // measured 0.55 for R = 2, d0 = 0.1
            for (i, a) in rods.iter().enumerate() {
                assert!((a.theta - k * a.y.atan2(a.x)).abs() < 1e-12);
                for b in &rods[i + 1..] {
                    let cp = closest_points_segment_segment(
                        [a.x, a.y],
                        [a.theta.cos(), a.theta.sin()],
                        0.5 * (a.length - d0),
                        [b.x, b.y],
                        [b.theta.cos(), b.theta.sin()],
                        0.5 * (b.length - d0),
                    );
                    assert!(cp.dist2 >= d0 * d0 * (1.0 - 1e-12));
                }
            }
        }
    }

    /// A patch too small for any rod (or rods too fat for their lengths, aspect_ratio ≤ 2)
    /// is refused naming defect_radius, not started as an empty colony (issue 17).
    #[test]
    fn an_empty_defect_patch_is_refused() {
        for (radius, aspect_ratio) in [(1e-9, 10.0), (0.05, 10.0), (3.0, 1.0)] {
            for initial in [InitialKind::PlusHalfDefect, InitialKind::MinusHalfDefect] {
                let p = Params { initial, defect_radius: radius, aspect_ratio, ..Params::default() };
                p.validate().unwrap();
                let e = initial_state(&p).unwrap_err().to_string();
                assert!(e.contains("`defect_radius`") && e.contains("places no rod"), "{e}");
            }
        }
        let p = Params { initial: InitialKind::PlusHalfDefect, defect_radius: 0.3, ..Params::default() };
        assert!(!initial_state(&p).unwrap().colony.is_empty());
    }

    /// A `strain` column names each founder's strain by name or index; an unknown one is an
    /// error naming the line and the value, and lengths are bounded by that strain's division
    /// length. Without the column every founder is of the first strain.
    #[test]
    fn csv_strain_column_by_name_or_index() {
        use crate::strain::Strain;
        let dir = tempfile::tempdir().unwrap();
        let strain = |name: &str, f: f64, l: f64| Strain {
            name: name.into(),
            growth_factor: f,
            division_length: l,
            death_rate: 0.0,
        };
        let p = Params { strains: vec![strain("A", 1.0, 1.0), strain("long", 2.0, 2.0)], ..Params::default() };
        let f = dir.path().join("s.csv");
        std::fs::write(&f, "x,y,theta,length,strain\n0,0,0,0.5,long\n3,0,0,1.5,1\n6,0,0,0.5,A\n9,0,0,0.5,0\n").unwrap();
        let (rods, strains) = read_founders_csv(&f, &p).unwrap();
        assert_eq!((rods.len(), strains), (4, vec![1, 1, 0, 0]));
        let p = Params { initial: InitialKind::Csv, initial_csv: Some(f.clone()), ..p };
        let s = initial_state(&p).unwrap();
        assert_eq!(s.colony.strain, vec![1, 1, 0, 0]);
        assert_eq!(s.lineage.get(1).strain, 1);
        // f = 2 doubles the drawn rate of the same id
        assert_eq!(s.colony.growth_rate[0], 2.0 * crate::growth::newborn_growth_rate(p.seed, 0));
        assert_eq!(s.colony.growth_rate[2], crate::growth::newborn_growth_rate(p.seed, 2));
        for (text, want) in [
            (
                "x,y,theta,length,strain\n0,0,0,0.5,B\n",
                ":2: column `strain`: `B` is no strain (the strains are A, long",
            ),
            ("x,y,theta,length,strain\n0,0,0,0.5,A\n3,0,0,0.5,2\n", ":3: column `strain`: index 2 is no strain"),
            ("x,y,theta,length,strain\n0,0,0,1.5,A\n", "outside (0, 1] (lengths are in l0; cells of strain `A` divide"),
            ("x,y,theta,length,strain\n0,0,0,2.5,long\n", "outside (0, 2]"),
        ] {
            std::fs::write(&f, text).unwrap();
            let e = read_founders_csv(&f, &p).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
        }
        // no strain table: the column may name the wild type only
        std::fs::write(&f, "x,y,theta,length,strain\n0,0,0,0.5,wild-type\n3,0,0,0.5,0\n").unwrap();
        assert_eq!(read_founders_csv(&f, &Params::default()).unwrap().1, vec![0, 0]);
        std::fs::write(&f, "x,y,theta,length,strain\n0,0,0,0.5,A\n").unwrap();
        assert!(read_founders_csv(&f, &Params::default()).is_err());
    }

    #[test]
    fn csv_errors_name_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let p = Params::default();
        let cases = [
            ("x,y,theta\n0,0,0\n", "missing column `length`"),
            ("x,y,theta,length\n0,0,abc,0.5\n", ":2: column `theta`"),
            ("x,y,theta,length\n0,0,0,0.5\n1,1,0\n", ":3: expected 4 fields"),
            ("x,y,theta,length\n0,0,0,nan\n", "not finite"),
            ("x,y,theta,length\n", "no rods"),
            ("x,y,theta,length\n0,0,0,0.5\n0,0.01,0,0.5\n", "lines 2 and 3"),
        ];
        for (i, (text, want)) in cases.iter().enumerate() {
            let f = dir.path().join(format!("c{i}.csv"));
            std::fs::write(&f, text).unwrap();
            let e = read_rods_csv(&f, &p).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
        }
        let f = dir.path().join("ok.csv");
        std::fs::write(&f, "length,theta,x,y\n0.5,1.0,2.0,3.0\n").unwrap();
        assert_eq!(read_rods_csv(&f, &p).unwrap(), vec![InitialRod { x: 2.0, y: 3.0, theta: 1.0, length: 0.5 }]);
    }
}
