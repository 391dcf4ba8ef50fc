//! Finite-time Lyapunov exponents (FTLE) of a 2D flow, on analytic flows or
//! on the gridded velocity fields of successive frames.
//!
//! Tracers are advected with classical RK4 from t0 to t0 + T. The flow-map
//! gradient F = ∂φ/∂x0 at each seed comes from four auxiliary tracers at
//! x0 ± δ·ê_x, x0 ± δ·ê_y (centred differences), the Cauchy–Green tensor is
//! C = FᵀF and FTLE = ln λ_max(C) / (2|T|) (Haller 2001; Shadden, Lekien &
//! Marsden 2005). A colony that grows uniformly, v = c·r, has F = e^{cT}·I and
//! FTLE = c = ½ d ln A/dt; so the seed's question — is there chaotic stretching
//! beyond the expansion? — is answered by FTLE − ½ d ln A/dt (the "relative" FTLE).

use rayon::prelude::*;

use crate::fields::Fields;
use crate::grid::{Grid, GridSpec};
use crate::msd::fit_line;

/// A velocity field v(t, x, y); `None` where it is undefined (outside the data).
pub trait VelocityField: Sync {
    fn velocity(&self, t: f64, x: f64, y: f64) -> Option<[f64; 2]>;
    /// [`VelocityField::velocity`] at each of four `points` (FTLE's auxiliary tracers) at one
    /// time `t`; `None` when it is undefined at any of them. A field may share the work that
    /// depends on `t` alone.
    fn velocities(&self, t: f64, points: [[f64; 2]; 4]) -> Option<[[f64; 2]; 4]> {
        let mut out = [[0.0; 2]; 4];
        for i in 0..4 {
            out[i] = self.velocity(t, points[i][0], points[i][1])?;
        }
        Some(out)
    }
}

/// Wraps a closure `|t, x, y| [vx, vy]` as a [`VelocityField`].
pub struct AnalyticFlow<F>(pub F);

impl<F: Fn(f64, f64, f64) -> [f64; 2] + Sync> VelocityField for AnalyticFlow<F> {
    fn velocity(&self, t: f64, x: f64, y: f64) -> Option<[f64; 2]> {
        Some((self.0)(t, x, y))
    }
}

/// Velocity fields of successive frames: bilinear in space within each frame,
/// linear in time between the two frames around t. Undefined before the first
/// and after the last frame and where either frame's field is NaN/outside its grid.
pub struct GriddedFlow {
    times: Vec<f64>,
    /// Per frame its grid and (vx, vy) at each point (read together: one cell lookup).
    specs: Vec<GridSpec>,
    v: Vec<Vec<[f64; 2]>>,
}

/// Errors building a [`GriddedFlow`].
#[derive(Debug, thiserror::Error)]
pub enum FlowError {
    #[error("need at least two frames, got {0}")]
    TooFewFrames(usize),
    #[error("frame times must be finite and strictly increasing (frame {0})")]
    Times(usize),
}

impl GriddedFlow {
    /// From `(time, fields)` per frame, using the density-normalised velocity.
    pub fn from_fields(frames: &[(f64, &Fields)]) -> Result<Self, FlowError> {
        if frames.len() < 2 {
            return Err(FlowError::TooFewFrames(frames.len()));
        }
        for k in 0..frames.len() {
            if !frames[k].0.is_finite() || (k > 0 && frames[k].0 <= frames[k - 1].0) {
                return Err(FlowError::Times(k));
            }
        }
        Ok(GriddedFlow {
            times: frames.iter().map(|f| f.0).collect(),
            specs: frames.iter().map(|f| f.1.spec).collect(),
            v: frames.iter().map(|f| f.1.vx.iter().zip(&f.1.vy).map(|(a, b)| [*a, *b]).collect()).collect(),
        })
    }
}

impl GriddedFlow {
    /// Frame k with times[k] ≤ t < times[k+1] (the last interval is closed) and the
    /// fraction s of the way to frame k + 1; `None` outside the frames' times.
    #[inline]
    fn when(&self, t: f64) -> Option<(usize, f64)> {
        let n = self.times.len();
        let (first, last) = (self.times[0], self.times[n - 1]);
        // RK4's last stage of a window is evaluated at t + h, which rounding can put an ulp or two past
        // the window's last frame; refusing it would lose every tracer of that window.
        let slack = 8.0 * f64::EPSILON * first.abs().max(last.abs());
        if !(t >= first - slack && t <= last + slack) {
            return None;
        }
        let t = t.clamp(first, last);
        let k = self.times.partition_point(|&s| s <= t).saturating_sub(1).min(n - 2);
        Some((k, (t - self.times[k]) / (self.times[k + 1] - self.times[k])))
    }

    /// The velocity at `p` a fraction `s` of the way from frame k to frame k + 1.
    #[inline]
    fn between(&self, (k, s): (usize, f64), p: [f64; 2]) -> Option<[f64; 2]> {
        let at = |m: usize| self.specs[m].bilinear_pair(&self.v[m], p[0], p[1]);
        let a = at(k)?;
        if s == 0.0 {
            return Some(a);
        }
        let b = at(k + 1)?;
        Some([(1.0 - s) * a[0] + s * b[0], (1.0 - s) * a[1] + s * b[1]])
    }
}

impl VelocityField for GriddedFlow {
    fn velocity(&self, t: f64, x: f64, y: f64) -> Option<[f64; 2]> {
        self.between(self.when(t)?, [x, y])
    }
    fn velocities(&self, t: f64, points: [[f64; 2]; 4]) -> Option<[[f64; 2]; 4]> {
        let when = self.when(t)?;
        let mut out = [[0.0; 2]; 4];
        for i in 0..4 {
            out[i] = self.between(when, points[i])?;
        }
        Some(out)
    }
}

/// One RK4 step of dx/dt = v(t, x).
fn rk4<V: VelocityField + ?Sized>(flow: &V, t: f64, p: [f64; 2], h: f64) -> Option<[f64; 2]> {
    let k1 = flow.velocity(t, p[0], p[1])?;
    let k2 = flow.velocity(t + h / 2.0, p[0] + h / 2.0 * k1[0], p[1] + h / 2.0 * k1[1])?;
    let k3 = flow.velocity(t + h / 2.0, p[0] + h / 2.0 * k2[0], p[1] + h / 2.0 * k2[1])?;
    let k4 = flow.velocity(t + h, p[0] + h * k3[0], p[1] + h * k3[1])?;
    Some([
        p[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        p[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
    ])
}

/// Advect a tracer from `p` at `t0` over `duration` (may be negative) in steps of at most `dt`.
/// `None` if the tracer leaves the region where the field is defined.
pub fn advect<V: VelocityField + ?Sized>(flow: &V, p: [f64; 2], t0: f64, duration: f64, dt: f64) -> Option<[f64; 2]> {
    let steps = (duration.abs() / dt).ceil().max(1.0) as usize;
    let h = duration / steps as f64;
    let mut q = p;
    for n in 0..steps {
        // t from the step count, not by accumulation, so the last step ends exactly at t0 + T.
        q = rk4(flow, t0 + n as f64 * h, q, h)?;
    }
    Some(q)
}

/// [`advect`] of four tracers in lock-step (the same steps and times), each the same to the bit
/// as on its own; `None` as soon as one of them leaves the region where the field is defined.
/// An RK4 step of one tracer is a chain of four dependent velocity lookups; the tracers'
/// chains are independent, and interleaving them lets the processor overlap them (and the
/// field look up what depends on the time once per stage, [`VelocityField::velocities`]).
pub fn advect4<V: VelocityField + ?Sized>(
    flow: &V,
    ps: [[f64; 2]; 4],
    t0: f64,
    duration: f64,
    dt: f64,
) -> Option<[[f64; 2]; 4]> {
    let steps = (duration.abs() / dt).ceil().max(1.0) as usize;
    let h = duration / steps as f64;
    let mut q = ps;
    for n in 0..steps {
        q = rk4_4(flow, t0 + n as f64 * h, q, h)?;
    }
    Some(q)
}

/// [`rk4`] of every tracer of `p`, stage by stage.
fn rk4_4<V: VelocityField + ?Sized>(flow: &V, t: f64, p: [[f64; 2]; 4], h: f64) -> Option<[[f64; 2]; 4]> {
    let k1: [[f64; 2]; 4] = flow.velocities(t, p)?;
    let k2: [[f64; 2]; 4] = flow.velocities(
        t + h / 2.0,
        std::array::from_fn(|i| [p[i][0] + h / 2.0 * k1[i][0], p[i][1] + h / 2.0 * k1[i][1]]),
    )?;
    let k3: [[f64; 2]; 4] = flow.velocities(
        t + h / 2.0,
        std::array::from_fn(|i| [p[i][0] + h / 2.0 * k2[i][0], p[i][1] + h / 2.0 * k2[i][1]]),
    )?;
    let k4: [[f64; 2]; 4] =
        flow.velocities(t + h, std::array::from_fn(|i| [p[i][0] + h * k3[i][0], p[i][1] + h * k3[i][1]]))?;
    let mut out = [[0.0; 2]; 4];
    for i in 0..4 {
        out[i] = [
            p[i][0] + h / 6.0 * (k1[i][0] + 2.0 * k2[i][0] + 2.0 * k3[i][0] + k4[i][0]),
            p[i][1] + h / 6.0 * (k1[i][1] + 2.0 * k2[i][1] + 2.0 * k3[i][1] + k4[i][1]),
        ];
    }
    Some(out)
}

/// FTLE parameters.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FtleParams {
    /// Start time and integration time T (negative for backward FTLE).
    pub t0: f64,
    pub duration: f64,
    /// Largest RK4 step.
    pub dt: f64,
    /// Offset δ of the auxiliary tracers (`None`: half the seed spacing).
    pub delta: Option<f64>,
}

/// FTLE on a grid of seeds, with summary statistics.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FtleResult {
    pub params: FtleParams,
    /// Seed grid; `ftle` is row-major on it (NaN: not seeded or tracer lost).
    pub spec: GridSpec,
    #[serde(skip)]
    pub ftle: Vec<f64>,
    /// Summary of the finite values.
    pub n: usize,
    pub mean: f64,
    pub median: f64,
    pub std: f64,
    pub max: f64,
    /// Uniform dilation rate ½ d ln A/dt used for the relative FTLE (0 if not given).
    pub dilation_rate: f64,
    /// mean − dilation_rate.
    pub mean_relative: f64,
}

impl FtleResult {
    /// The raw FTLE as a grid.
    pub fn grid(&self) -> Grid {
        Grid { spec: self.spec, data: self.ftle.clone() }
    }
    /// FTLE − dilation_rate as a grid.
    pub fn relative_grid(&self) -> Grid {
        Grid { spec: self.spec, data: self.ftle.iter().map(|v| v - self.dilation_rate).collect() }
    }
}

/// FTLE at the points of `seeds` where `seed_mask` (row-major on `seeds`, `None`: all) is true.
pub fn ftle<V: VelocityField + ?Sized>(
    flow: &V,
    seeds: GridSpec,
    seed_mask: Option<&[bool]>,
    params: &FtleParams,
    dilation_rate: f64,
) -> FtleResult {
    let delta = params.delta.unwrap_or(0.5 * seeds.spacing);
    let t = params.duration.abs();
    let values: Vec<f64> = (0..seeds.len())
        .into_par_iter()
        .map(|k| {
            if seed_mask.is_some_and(|m| !m[k]) {
                return f64::NAN;
            }
            let (x, y) = (seeds.x(k % seeds.nx), seeds.y(k / seeds.nx));
            // The four auxiliary tracers x0 ± δ·ê_x, x0 ± δ·ê_y (NaN when one is lost).
            let start = [(delta, 0.0), (-delta, 0.0), (0.0, delta), (0.0, -delta)].map(|(dx, dy)| [x + dx, y + dy]);
            let Some([xp, xm, yp, ym]) = advect4(flow, start, params.t0, params.duration, params.dt) else {
                return f64::NAN;
            };
            // F columns: ∂φ/∂x0 and ∂φ/∂y0.
            let (a, c) = ((xp[0] - xm[0]) / (2.0 * delta), (xp[1] - xm[1]) / (2.0 * delta));
            let (b, d) = ((yp[0] - ym[0]) / (2.0 * delta), (yp[1] - ym[1]) / (2.0 * delta));
            // C = FᵀF = [[a²+c², ab+cd], [ab+cd, b²+d²]].
            let (c11, c12, c22) = (a * a + c * c, a * b + c * d, b * b + d * d);
            let tr = c11 + c22;
            let disc = ((c11 - c22).powi(2) + 4.0 * c12 * c12).sqrt();
            let lmax = 0.5 * (tr + disc);
            if lmax > 0.0 && t > 0.0 {
                lmax.ln() / (2.0 * t)
            } else {
                f64::NAN
            }
        })
        .collect();
    let mut fin: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    fin.sort_by(f64::total_cmp);
    let n = fin.len();
    let mean = if n > 0 { fin.iter().sum::<f64>() / n as f64 } else { f64::NAN };
    let std =
        if n > 1 { (fin.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt() } else { f64::NAN };
    let median = if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        fin[n / 2]
    } else {
        0.5 * (fin[n / 2 - 1] + fin[n / 2])
    };
    FtleResult {
        params: params.clone(),
        spec: seeds,
        ftle: values,
        n,
        mean,
        median,
        std,
        max: fin.last().copied().unwrap_or(f64::NAN),
        dilation_rate,
        mean_relative: mean - dilation_rate,
    }
}

/// Uniform dilation rate ½ d ln A/dt: half the least-squares slope of ln A
/// versus t. `None` with fewer than two positive areas at distinct times.
pub fn dilation_rate(times: &[f64], areas: &[f64]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = times.iter().zip(areas).filter(|(_, a)| **a > 0.0).map(|(t, a)| (*t, a.ln())).collect();
    fit_line(&pts).map(|(slope, _)| 0.5 * slope)
}

/// Colony area as the sum of rod areas, (l − d0)·d0 + π d0²/4 per
/// spherocylinder of tip-to-tip length l (rods shorter than d0 count as disks).
pub fn rod_area(snap: &crate::Snapshot) -> f64 {
    let d = snap.diameter;
    snap.rods.iter().map(|r| (r.length - d).max(0.0) * d + std::f64::consts::PI * d * d / 4.0).sum()
}

/// FTLE of a sequence of frames over their whole time span: seeds on the
/// first frame's grid (spacing × `seed_stride`) inside its colony mask, the
/// dilation rate from the mask areas of all frames.
pub fn ftle_of_frames(frames: &[(f64, &Fields)], seed_stride: usize, dt: f64) -> Result<FtleResult, FlowError> {
    let flow = GriddedFlow::from_fields(frames)?;
    let first = frames[0].1;
    let stride = seed_stride.max(1);
    let s = first.spec;
    let seeds = GridSpec {
        origin: s.origin,
        spacing: s.spacing * stride as f64,
        nx: s.nx.div_ceil(stride),
        ny: s.ny.div_ceil(stride),
    };
    let mask: Vec<bool> =
        (0..seeds.len()).map(|k| first.mask[s.index((k % seeds.nx) * stride, (k / seeds.nx) * stride)]).collect();
    let times: Vec<f64> = frames.iter().map(|f| f.0).collect();
    let areas: Vec<f64> = frames.iter().map(|f| f.1.mask_area()).collect();
    let rate = dilation_rate(&times, &areas).unwrap_or(0.0);
    let t0 = times[0];
    let params = FtleParams { t0, duration: times[times.len() - 1] - t0, dt, delta: Some(0.5 * s.spacing) };
    Ok(ftle(&flow, seeds, Some(&mask), &params, rate))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fields::{compute_fields, FieldParams};
    use crate::{Rod, Snapshot};

    fn bits(p: Option<[[f64; 2]; 4]>) -> Option<[[u64; 2]; 4]> {
        p.map(|q| q.map(|v| v.map(f64::to_bits)))
    }

    /// `advect4` is `advect` of each tracer, to the bit, on an analytic flow and on gridded
    /// fields (where tracers get lost at the colony's edge).
    #[test]
    fn tracers_in_lock_step_are_each_tracer_alone() {
        let flow = AnalyticFlow(|t: f64, x: f64, y: f64| [(1.3 * y).sin() + 0.3 * x * t, (0.7 * x).cos() * y - 0.1]);
        let start = [[0.1, 0.2], [-0.4, 0.9], [2.0, -1.0], [0.0, 0.0]];
        for (t0, duration, dt) in [(0.0, 1.0, 0.01), (0.5, -0.7, 0.03), (1.0, 0.05, 0.1)] {
            let one = start.map(|p| advect(&flow, p, t0, duration, dt).unwrap());
            assert_eq!(bits(advect4(&flow, start, t0, duration, dt)), bits(Some(one)));
        }
        let frame = |t: f64| {
            let rods = (0..60)
                .map(|k| {
                    let (x, y) = ((k % 10) as f64 * 0.3, (k / 10) as f64 * 0.12);
                    Rod { vx: 0.2 * x, vy: 0.3 * y - 0.05 * x, ..Rod::new(x + t * 0.2 * x, y, 0.1 * k as f64, 0.5) }
                })
                .collect();
            compute_fields(&Snapshot::new(rods, 0.1, t), &FieldParams::default()).unwrap()
        };
        let (f0, f1) = (frame(0.0), frame(0.5));
        let flow = GriddedFlow::from_fields(&[(0.0, &f0), (0.5, &f1)]).unwrap();
        let (mut kept, mut lost) = (0, 0);
        for k in 0..200 {
            let (x, y) = (-0.5 + 0.02 * k as f64, 0.05 + 0.003 * k as f64);
            let start = [[x, y], [x + 0.05, y], [x, y + 0.05], [x - 0.05, y - 0.01]];
            let one: Option<Vec<[f64; 2]>> = start.iter().map(|&p| advect(&flow, p, 0.0, 0.5, 0.01)).collect();
            let want = one.map(|v| [v[0], v[1], v[2], v[3]]);
            assert_eq!(bits(advect4(&flow, start, 0.0, 0.5, 0.01)), bits(want), "start {start:?}");
            if want.is_some() {
                kept += 1
            } else {
                lost += 1
            }
        }
        assert!(kept > 20 && lost >= 10, "kept {kept}, lost {lost}");
    }
}
