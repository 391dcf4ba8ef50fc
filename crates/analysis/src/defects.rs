//! Topological defects of the director field: winding numbers on small
//! circuits, clustering of candidates, and the +1/2 heading.
//!
//! Method (seed, "Nematic order and defects in a growing colony"): integrate
//! the change of director angle around a small circuit about every grid point;
//! points whose circuit winds by ±1/2 are candidates, and each connected
//! cluster of same-charge candidates is one defect at the candidates' centroid.
//! The +1/2 heading is p_μ = −∂_ν Q_μν / |∂_ν Q_μν| at the core (seed, "Motion
//! of nematic defects"). For the ideal defect θ = φ/2 (Q_xx = cos φ, Q_xy = sin φ)
//! ∂_ν Q_xν = ∂x(x/r) + ∂y(y/r) = 1/r and ∂_ν Q_yν = ∂x(y/r) − ∂y(x/r) = 0, so
//! p = (−1, 0): the side where rods bend around the core, the comet's head.

use std::f64::consts::PI;
use std::io::Write;

use crate::fields::{divergence_q, Fields};

/// Parameters of [`find_defects`]; `Default` gives the documented defaults.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DefectParams {
    /// Circuit = boundary of the square of half-width k grid cells about a
    /// point (8k points). Default 2 (radius 2 spacings = σ at default spacing).
    pub loop_half_width: usize,
    /// Extra distance (in σ) that the whole circuit must keep from any point
    /// outside the colony mask. Default 1: the director at the colony edge is
    /// dominated by the last row of rods and by the smoothing tail.
    pub edge_margin_sigmas: f64,
    /// Same-charge candidates at most this many grid spacings apart join one
    /// cluster. Default 1.5 (the 8 nearest neighbours).
    pub cluster_spacings: f64,
    /// Clusters with fewer candidates are dropped. Default 1 (keep all); an
    /// isolated defect yields (2k)² candidates.
    pub min_candidates: usize,
    /// The heading averages −∂_ν Q_μν over grid points within this many σ of
    /// the core. Default 1.
    pub heading_radius_sigmas: f64,
}

impl Default for DefectParams {
    fn default() -> Self {
        DefectParams {
            loop_half_width: 2,
            edge_margin_sigmas: 1.0,
            cluster_spacings: 1.5,
            min_candidates: 1,
            heading_radius_sigmas: 1.0,
        }
    }
}

/// One defect.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Defect {
    pub x: f64,
    pub y: f64,
    /// +0.5 or −0.5.
    pub charge: f64,
    /// Unit heading (p_x, p_y) for +1/2 defects, `None` for −1/2 (threefold symmetric)
    /// or where ∂_ν Q_μν vanishes (omitted from JSON when absent).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heading: Option<[f64; 2]>,
    /// Number of candidate grid points in the cluster.
    pub candidates: usize,
}

/// JSON shape of one frame's defects: `{"defects": [{"x", "y", "charge", "heading"?, "candidates"}, …]}`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DefectList {
    pub defects: Vec<Defect>,
}

/// Wrap an angle difference into (−π/2, π/2] (the director is apolar).
fn wrap_half_pi(d: f64) -> f64 {
    let mut d = d.rem_euclid(PI);
    if d > PI / 2.0 {
        d -= PI;
    }
    d
}

/// Winding number of the director angle `angle` around the square circuit
/// of half-width k about (i, j) (counter-clockwise), or `None` if a value is NaN.
pub fn winding(fields: &Fields, i: usize, j: usize, k: usize) -> Option<f64> {
    let spec = &fields.spec;
    let (i, j, k) = (i as i64, j as i64, k as i64);
    if i < k || j < k || i + k >= spec.nx as i64 || j + k >= spec.ny as i64 || k == 0 {
        return None;
    }
    // Counter-clockwise walk starting at the lower-left corner.
    let mut pts = Vec::with_capacity(8 * k as usize);
    for t in -k..k {
        pts.push((i + t, j - k));
    }
    for t in -k..k {
        pts.push((i + k, j + t));
    }
    for t in -k..k {
        pts.push((i - t, j + k));
    }
    for t in -k..k {
        pts.push((i - k, j - t));
    }
    let ang = |p: (i64, i64)| fields.angle[spec.index(p.0 as usize, p.1 as usize)];
    let mut total = 0.0;
    for n in 0..pts.len() {
        let (a, b) = (ang(pts[n]), ang(pts[(n + 1) % pts.len()]));
        if !(a.is_finite() && b.is_finite()) {
            return None;
        }
        total += wrap_half_pi(b - a);
    }
    Some(total / (2.0 * PI))
}

/// Mask eroded by a square of half-width `r` points: true where every point
/// within Chebyshev distance r is in the mask (points near the grid border are false).
fn erode(mask: &[bool], nx: usize, ny: usize, r: usize) -> Vec<bool> {
    // Separable: a run-length pass along x, then along y.
    let pass = |src: &[bool], len: usize, count: usize, at: &dyn Fn(usize, usize) -> usize| -> Vec<bool> {
        let mut out = vec![false; src.len()];
        for line in 0..count {
            let mut run = 0usize; // consecutive true values ending at t
            let mut runs = vec![0usize; len];
            for (t, slot) in runs.iter_mut().enumerate() {
                run = if src[at(line, t)] { run + 1 } else { 0 };
                *slot = run;
            }
            for t in r..len.saturating_sub(r) {
                out[at(line, t)] = runs[t + r] > 2 * r;
            }
        }
        out
    };
    let a = pass(mask, nx, ny, &|line, t| line * nx + t);
    pass(&a, ny, nx, &|line, t| t * nx + line)
}

/// Find the ±1/2 defects of `fields`.
///
/// Behaviour: candidates are grid points whose whole circuit, widened by the
/// edge margin, lies inside the colony mask and whose winding number rounds to
/// ±1/2; same-charge candidates within `cluster_spacings` are merged (union–find);
/// the defect sits at the cluster centroid. Winding numbers of other values
/// (|w| ≥ 1, only possible for large circuits) are ignored. Output order:
/// by the cluster's first candidate in row-major order (deterministic).
pub fn find_defects(fields: &Fields, params: &DefectParams) -> Vec<Defect> {
    let spec = fields.spec;
    let k = params.loop_half_width.max(1);
    let margin = (params.edge_margin_sigmas.max(0.0) * fields.sigma / spec.spacing).ceil() as usize;
    let inside = erode(&fields.mask, spec.nx, spec.ny, k + margin);
    let mut cands: Vec<(usize, usize, f64)> = Vec::new();
    for j in 0..spec.ny {
        for i in 0..spec.nx {
            if !inside[spec.index(i, j)] {
                continue;
            }
            if let Some(w) = winding(fields, i, j, k) {
                let q = (2.0 * w).round() / 2.0;
                if q.abs() == 0.5 {
                    cands.push((i, j, q));
                }
            }
        }
    }
    // Union–find over candidates; neighbours found through a point → candidate map.
    let mut at = std::collections::HashMap::with_capacity(cands.len());
    for (n, c) in cands.iter().enumerate() {
        at.insert((c.0, c.1), n);
    }
    let mut parent: Vec<usize> = (0..cands.len()).collect();
    fn root(p: &mut [usize], mut a: usize) -> usize {
        while p[a] != a {
            p[a] = p[p[a]];
            a = p[a];
        }
        a
    }
    let reach = params.cluster_spacings.max(0.0);
    let ri = reach.floor() as i64;
    for (n, c) in cands.iter().enumerate() {
        for dj in -ri..=ri {
            for di in -ri..=ri {
                if ((di * di + dj * dj) as f64).sqrt() > reach || (di, dj) == (0, 0) {
                    continue;
                }
                let (ii, jj) = (c.0 as i64 + di, c.1 as i64 + dj);
                if ii < 0 || jj < 0 {
                    continue;
                }
                if let Some(&m) = at.get(&(ii as usize, jj as usize)) {
                    if cands[m].2 == c.2 {
                        let (a, b) = (root(&mut parent, n), root(&mut parent, m));
                        if a != b {
                            parent[a.max(b)] = a.min(b);
                        }
                    }
                }
            }
        }
    }
    let mut clusters: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for n in 0..cands.len() {
        let r = root(&mut parent, n);
        clusters.entry(r).or_default().push(n);
    }
    let (px, py) = divergence_q(&spec, &fields.qxx, &fields.qxy);
    let hr = params.heading_radius_sigmas.max(0.0) * fields.sigma;
    let mut out = Vec::new();
    for members in clusters.values() {
        if members.len() < params.min_candidates {
            continue;
        }
        let m = members.len() as f64;
        let x = members.iter().map(|&n| spec.x(cands[n].0)).sum::<f64>() / m;
        let y = members.iter().map(|&n| spec.y(cands[n].1)).sum::<f64>() / m;
        let charge = cands[members[0]].2;
        let (x, y) = refine_core(fields, x, y, k as f64 * spec.spacing).unwrap_or((x, y));
        let heading = if charge > 0.0 { heading_at(&spec, &px, &py, x, y, hr) } else { None };
        out.push(Defect { x, y, charge, heading, candidates: members.len() });
    }
    out
}

/// Sub-grid core position: the zero of the raw Q tensor, with Q_xx and Q_xy
/// each fitted by least squares as a linear function a + b·Δx + c·Δy over the
/// grid points within `radius` of (x, y). Near a ±1/2 core both components
/// vanish linearly, so the fit locates the core to a fraction of the spacing.
/// `None` (keep the centroid) when the fit is singular or its zero lies
/// farther than `radius` from (x, y).
fn refine_core(fields: &Fields, x: f64, y: f64, radius: f64) -> Option<(f64, f64)> {
    let spec = &fields.spec;
    let h = spec.spacing;
    let r = (radius / h).ceil() as i64 + 1;
    let (ci, cj) = (((x - spec.origin[0]) / h).round() as i64, ((y - spec.origin[1]) / h).round() as i64);
    // Normal equations for [1, dx, dy].
    let mut m = [[0.0f64; 3]; 3];
    let mut bx = [0.0f64; 3];
    let mut by = [0.0f64; 3];
    for j in cj - r..=cj + r {
        for i in ci - r..=ci + r {
            if i < 0 || j < 0 || i >= spec.nx as i64 || j >= spec.ny as i64 {
                continue;
            }
            let (dx, dy) = (spec.x(i as usize) - x, spec.y(j as usize) - y);
            if dx.hypot(dy) > radius {
                continue;
            }
            let k = spec.index(i as usize, j as usize);
            let f = [1.0, dx / h, dy / h];
            for a in 0..3 {
                for b in 0..3 {
                    m[a][b] += f[a] * f[b];
                }
                bx[a] += f[a] * fields.qxx_raw[k];
                by[a] += f[a] * fields.qxy_raw[k];
            }
        }
    }
    let cx = solve3(m, bx)?;
    let cy = solve3(m, by)?;
    // Zero of (cx0 + cx1 u + cx2 v, cy0 + cy1 u + cy2 v) in grid units (u, v).
    let det = cx[1] * cy[2] - cx[2] * cy[1];
    if det.abs() < 1e-300 {
        return None;
    }
    let u = (-cx[0] * cy[2] + cx[2] * cy[0]) / det;
    let v = (-cx[1] * cy[0] + cx[0] * cy[1]) / det;
    let (nx_, ny_) = (x + u * h, y + v * h);
    ((u * h).hypot(v * h) <= radius && nx_.is_finite() && ny_.is_finite()).then_some((nx_, ny_))
}

/// Solve the 3×3 system m·c = b by Cramer's rule (`None` if singular).
fn solve3(m: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det3 = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det3(m);
    if d.is_nan() || d.abs() <= 1e-12 {
        return None;
    }
    let mut out = [0.0; 3];
    for (c, slot) in out.iter_mut().enumerate() {
        let mut mc = m;
        for r in 0..3 {
            mc[r][c] = b[r];
        }
        *slot = det3(mc) / d;
    }
    Some(out)
}

/// −(mean of ∂_ν Q_μν over points within `radius` of (x, y)), normalised;
/// falls back to bilinear interpolation at (x, y) when no point is that close.
fn heading_at(spec: &crate::grid::GridSpec, px: &[f64], py: &[f64], x: f64, y: f64, radius: f64) -> Option<[f64; 2]> {
    let h = spec.spacing;
    let (ci, cj) = ((x - spec.origin[0]) / h, (y - spec.origin[1]) / h);
    let r = (radius / h).ceil() as i64;
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0usize);
    for j in (cj.floor() as i64 - r)..=(cj.ceil() as i64 + r) {
        for i in (ci.floor() as i64 - r)..=(ci.ceil() as i64 + r) {
            if i < 0 || j < 0 || i >= spec.nx as i64 || j >= spec.ny as i64 {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            if (spec.x(i) - x).hypot(spec.y(j) - y) > radius {
                continue;
            }
            let k = spec.index(i, j);
            if px[k].is_finite() && py[k].is_finite() {
                sx += px[k];
                sy += py[k];
                n += 1;
            }
        }
    }
    if n == 0 {
        sx = spec.bilinear(px, x, y)?;
        sy = spec.bilinear(py, x, y)?;
    }
    let norm = sx.hypot(sy);
    (norm > 0.0).then(|| [-sx / norm, -sy / norm])
}

/// CSV columns written by [`write_defects_csv`].
pub const DEFECT_CSV_HEADER: &str = "frame,time,x,y,charge,heading_x,heading_y,candidates";

/// Write defects of one frame as CSV rows (header first when `header`).
/// Columns: frame index, time, position, charge (±0.5), unit heading (empty for −1/2),
/// number of candidate grid points.
pub fn write_defects_csv<W: Write>(
    mut w: W,
    frame: usize,
    time: f64,
    defects: &[Defect],
    header: bool,
) -> std::io::Result<()> {
    if header {
        writeln!(w, "{DEFECT_CSV_HEADER}")?;
    }
    for d in defects {
        let (hx, hy) = match d.heading {
            Some([a, b]) => (a.to_string(), b.to_string()),
            None => (String::new(), String::new()),
        };
        writeln!(w, "{frame},{time},{},{},{},{hx},{hy},{}", d.x, d.y, d.charge, d.candidates)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_shape() {
        let l = DefectList {
            defects: vec![
                Defect { x: 1.0, y: 2.0, charge: 0.5, heading: Some([-1.0, 0.0]), candidates: 16 },
                Defect { x: 0.0, y: 0.0, charge: -0.5, heading: None, candidates: 9 },
            ],
        };
        let v = serde_json::to_value(&l).unwrap();
        assert_eq!(v["defects"][0]["heading"], serde_json::json!([-1.0, 0.0]));
        assert!(v["defects"][1].get("heading").is_none());
        assert_eq!(v["defects"][1]["charge"], -0.5);
    }

    #[test]
    fn wrap_and_erode() {
        assert!((wrap_half_pi(PI - 0.1) + 0.1).abs() < 1e-12);
        assert!((wrap_half_pi(-PI + 0.1) - 0.1).abs() < 1e-12);
        assert!((wrap_half_pi(0.3) - 0.3).abs() < 1e-12);
        // 7x5 mask all true except one point: erosion by 1 removes its 3x3 neighbourhood and the border.
        let (nx, ny) = (7, 5);
        let mut m = vec![true; nx * ny];
        m[2 * nx + 4] = false;
        let e = erode(&m, nx, ny, 1);
        let want: Vec<bool> = (0..nx * ny)
            .map(|k| (1..nx - 1).contains(&(k % nx)) && (1..ny - 1).contains(&(k / nx)) && (k % nx).abs_diff(4) > 1)
            .collect();
        assert_eq!(e, want);
    }
}
