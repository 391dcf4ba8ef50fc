//! The contact energy, its gradient and its Gauss–Newton Hessian at one configuration.
//!
//! Energy (Hertz): U = Σ_c (2/5)·F0·√d0·h_c^{5/2}. Its negative gradient with respect
//! to the generalised coordinates q = (x_i, y_i, θ_i) is the contact force and torque of
//! [`crate::contact::hertz_contact`] (envelope theorem: the closest-point parameters are
//! stationary, so ∂δ/∂q is taken at fixed contact points), i.e. f_c = E'(h_c)·∇h_c with
//! E'(h) = F0√d0 h^{3/2} = |F_c|, and the 6-vector f_c = (F, τ_i, −F, τ_j) on the two rods.
//!
//! Hessian: ∇²E_c = E''(h)·∇h∇hᵀ + E'(h)·∇²h. The first term is positive semidefinite
//! (E'' = k = (3/2)F0√d0√h ≥ 0); the second carries the curvature of the distance and
//! is indefinite, so it is dropped (Gauss–Newton). With ∇h = −f_c/|F_c| the kept term is
//! H_c = k_c·g_c g_cᵀ, g_c = f_c/|F_c|, a rank-one 6×6 block per touching pair.
//!
//! Everything is evaluated in the fixed-order two-pass scheme of [`crate::forces`]
//! (pairs in parallel, stored by pair index; then every cell gathers its pairs in
//! increasing pair index), so results are bit-identical for any thread count.

use super::linalg::{det_sum, V3};
use crate::colony::Colony;
use crate::contact::{hertz_contact, RodGeom};
use crate::forces::{ContactLaw, MIN_CHUNK};
use crate::neighbor::VerletList;
use rayon::prelude::*;

/// One pair of the Verlet list at the current configuration.
#[derive(Clone, Copy, Debug, Default)]
pub struct PairTerm {
    /// unit generalised direction g_c = f_c/|F_c|: (x_i, y_i, θ_i, x_j, y_j, θ_j)
    pub g: [f64; 6],
    /// contact stiffness k_c = dF/dh (0 when not touching)
    pub k: f64,
    /// Hertz energy (2/5)·|F|·h of the pair (0 when not touching)
    pub energy: f64,
    /// |F_c|
    pub force: f64,
    /// the generalised force f_c on i (first three) and j (last three)
    pub f: [f64; 6],
    /// kink stiffness of the relative rotation θ_i − θ_j (see [`kink_stiffness`])
    pub kr: f64,
    /// |τ| on both rods when the pair sits on the kink (relative angle < [`KINK_CONVERGED`]),
    /// else 0: there the torque is only defined up to a flip of sign
    pub kink_torque: [f64; 2],
}

/// Relative angle (rad) within which a pair counts as sitting on the kink for the
/// convergence test: its torque may flip sign (the subgradient of U spans ±|τ|).
pub const KINK_CONVERGED: f64 = 1e-3;

/// Relative angle below which a side-by-side pair counts as sitting on the kink of U.
pub const KINK_ANGLE: f64 = 0.1;
/// Floor of the relative angle in the secant (caps the kink stiffness).
pub const KINK_FLOOR: f64 = 1e-4;

/// Secant stiffness of the kink of U at parallel alignment.
///
/// For two nearly parallel rods side by side the closest backbone points sit at
/// one end of the shared interval and jump to the other end as the relative angle
/// φ changes sign, so U ≈ U0 + a·|φ| has a kink at φ = 0 (the torque flips sign).
/// A Newton model built from the gradient on one side overshoots it and the line
/// search then crawls. Adding the secant curvature a/|φ| of the kink to the model
/// in the relative rotation (θ_i − θ_j) sends a Newton step to the kink instead,
/// as iteratively reweighted least squares does for |φ|. Only the model (the search
/// direction) changes; the energy, forces and the solution are those of the Hertz law.
#[inline]
/// Returns the stiffness and the relative angle φ ∈ [0, π/2].
pub fn kink_stiffness(torque_i: f64, torque_j: f64, axis_i: [f64; 2], axis_j: [f64; 2]) -> (f64, f64) {
    let sin = (axis_i[0] * axis_j[1] - axis_i[1] * axis_j[0]).abs();
    let cos = (axis_i[0] * axis_j[0] + axis_i[1] * axis_j[1]).abs();
    let phi = sin.atan2(cos);
    let k = if phi < KINK_ANGLE { 0.5 * (torque_i.abs() + torque_j.abs()) / phi.max(KINK_FLOOR) } else { 0.0 };
    (k, phi)
}

/// Energy, forces and Hessian data of one configuration.
#[derive(Clone, Debug, Default)]
pub struct Evaluation {
    pub pairs: Vec<PairTerm>,
    /// contact force and torque on each cell (−∂U/∂q_i)
    pub force: Vec<V3>,
    /// per cell: twice the summed |τ| of its pairs on the kink (how far the torque may move)
    pub kink_slack: Vec<f64>,
    /// number of touching pairs and their mean force magnitude (fixed-order sum)
    pub contacts: usize,
    pub mean_force: f64,
    geom: Vec<RodGeom>,
}

impl Evaluation {
    /// Evaluate every pair of `list` on the configuration held by `c`.
    pub fn compute(&mut self, c: &Colony, list: &VerletList, law: ContactLaw) {
        let n = c.len();
        self.geom.resize(n, RodGeom::new(0.0, 0.0, 0.0, 0.0, law.d0));
        self.geom.par_iter_mut().with_min_len(MIN_CHUNK).enumerate().for_each(|(i, g)| *g = RodGeom::new(c.x[i], c.y[i], c.theta[i], c.length[i], law.d0));
        let geom = &self.geom;
        self.pairs.resize(list.pairs.len(), PairTerm::default());
        self.pairs.par_iter_mut().with_min_len(MIN_CHUNK).zip(list.pairs.par_iter()).for_each(|(out, p)| {
            let (ga, gb) = (&geom[p[0] as usize], &geom[p[1] as usize]);
            let ct = hertz_contact(ga, gb, law.f0_sqrt_d0, law.d0);
            let mag = (ct.force[0] * ct.force[0] + ct.force[1] * ct.force[1]).sqrt();
            *out = if ct.overlap > 0.0 && mag > 0.0 {
                let f = [ct.force[0], ct.force[1], ct.torque_i, -ct.force[0], -ct.force[1], ct.torque_j];
                let inv = 1.0 / mag;
                let (kr, phi) = kink_stiffness(ct.torque_i, ct.torque_j, ga.axis, gb.axis);
                let kink_torque = if phi < KINK_CONVERGED { [ct.torque_i.abs(), ct.torque_j.abs()] } else { [0.0; 2] };
                PairTerm { g: f.map(|v| v * inv), k: ct.stiffness, energy: 0.4 * mag * ct.overlap, force: mag, f, kr, kink_torque }
            } else {
                PairTerm::default()
            };
        });
        let pairs = &self.pairs;
        self.force.resize(n, [0.0; 3]);
        self.force.par_iter_mut().with_min_len(MIN_CHUNK).enumerate().for_each(|(i, out)| {
            let mut s = [0.0; 3];
            for &e in &list.adj[list.adj_start[i] as usize..list.adj_start[i + 1] as usize] {
                let pt = &pairs[(e >> 1) as usize];
                let o = 3 * (e & 1) as usize;
                s[0] += pt.f[o];
                s[1] += pt.f[o + 1];
                s[2] += pt.f[o + 2];
            }
            *out = s;
        });
        self.kink_slack.resize(n, 0.0);
        self.kink_slack.par_iter_mut().with_min_len(MIN_CHUNK).enumerate().for_each(|(i, out)| {
            let mut s = 0.0;
            for &e in &list.adj[list.adj_start[i] as usize..list.adj_start[i + 1] as usize] {
                s += 2.0 * pairs[(e >> 1) as usize].kink_torque[(e & 1) as usize];
            }
            *out = s;
        });
        self.contacts = det_sum(pairs.len(), |k| if pairs[k].k > 0.0 { 1.0 } else { 0.0 }) as usize;
        let total = det_sum(pairs.len(), |k| pairs[k].force);
        self.mean_force = if self.contacts > 0 { total / self.contacts as f64 } else { 0.0 };
    }

    /// Σ_c (E_c(other) − E_c(self)) over the pairs of the same list, in fixed order:
    /// the energy change between two configurations without the cancellation error
    /// of subtracting two large totals.
    pub fn energy_change_to(&self, other: &Evaluation) -> f64 {
        let (a, b) = (&self.pairs, &other.pairs);
        det_sum(a.len(), |k| b[k].energy - a[k].energy)
    }

    /// Σ_c E_c, the total contact energy.
    pub fn energy(&self) -> f64 {
        det_sum(self.pairs.len(), |k| self.pairs[k].energy)
    }

    /// out = (diag(m_inv_dt) + H)·v, H the Gauss–Newton Hessian plus the kink terms
    /// kr·(e_θi − e_θj)(e_θi − e_θj)ᵀ. `scratch` holds two values per pair.
    pub fn apply(&self, list: &VerletList, m_inv_dt: &[V3], v: &[V3], scratch: &mut Vec<[f64; 2]>, out: &mut [V3]) {
        scratch.resize(self.pairs.len(), [0.0; 2]);
        scratch.par_iter_mut().with_min_len(MIN_CHUNK).zip(self.pairs.par_iter()).zip(list.pairs.par_iter()).for_each(|((s, pt), p)| {
            *s = if pt.k > 0.0 {
                let (vi, vj) = (&v[p[0] as usize], &v[p[1] as usize]);
                let g = &pt.g;
                [pt.k * (g[0] * vi[0] + g[1] * vi[1] + g[2] * vi[2] + g[3] * vj[0] + g[4] * vj[1] + g[5] * vj[2]), pt.kr * (vi[2] - vj[2])]
            } else {
                [0.0; 2]
            };
        });
        let (pairs, scratch) = (&self.pairs, &*scratch);
        out.par_iter_mut().with_min_len(MIN_CHUNK).enumerate().for_each(|(i, o)| {
            let m = &m_inv_dt[i];
            let mut s = [m[0] * v[i][0], m[1] * v[i][1], m[2] * v[i][2]];
            for &e in &list.adj[list.adj_start[i] as usize..list.adj_start[i + 1] as usize] {
                let k = (e >> 1) as usize;
                let [w, wr] = scratch[k];
                if w != 0.0 {
                    let g = &pairs[k].g[3 * (e & 1) as usize..];
                    s[0] += w * g[0];
                    s[1] += w * g[1];
                    s[2] += w * g[2];
                    s[2] += if e & 1 == 0 { wr } else { -wr };
                }
            }
            *o = s;
        });
    }

    /// The 3×3 diagonal blocks of diag(m_inv_dt) + H, packed [00, 01, 02, 11, 12, 22]
    /// (the block-Jacobi preconditioner).
    pub fn diagonal_blocks(&self, list: &VerletList, m_inv_dt: &[V3], out: &mut Vec<[f64; 6]>) {
        out.resize(m_inv_dt.len(), [0.0; 6]);
        let pairs = &self.pairs;
        out.par_iter_mut().with_min_len(MIN_CHUNK).enumerate().for_each(|(i, o)| {
            let m = &m_inv_dt[i];
            let mut b = [m[0], 0.0, 0.0, m[1], 0.0, m[2]];
            for &e in &list.adj[list.adj_start[i] as usize..list.adj_start[i + 1] as usize] {
                let pt = &pairs[(e >> 1) as usize];
                if pt.k > 0.0 {
                    let g = &pt.g[3 * (e & 1) as usize..];
                    b[0] += pt.k * g[0] * g[0];
                    b[1] += pt.k * g[0] * g[1];
                    b[2] += pt.k * g[0] * g[2];
                    b[3] += pt.k * g[1] * g[1];
                    b[4] += pt.k * g[1] * g[2];
                    b[5] += pt.k * g[2] * g[2] + pt.kr;
                }
            }
            *o = b;
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair_colony() -> Colony {
        let mut c = Colony::default();
        // a side contact (non-parallel) and a tip-to-side contact, overlaps of a few % of d0
        c.push(0.0, 0.0, 0.02, 0.8, 0.0, 0);
        c.push(0.1, 0.093, -0.03, 0.8, 0.0, 1);
        c.push(0.66, 0.03, 0.3, 0.7, 0.0, 2);
        c
    }

    fn eval(c: &mut Colony, law: ContactLaw) -> (Evaluation, VerletList) {
        let mut vl = VerletList::default();
        vl.rebuild(c, law.d0, 0.05);
        let mut e = Evaluation::default();
        e.compute(c, &vl, law);
        (e, vl)
    }

    /// The force is minus the gradient of the Hertz energy U = Σ (2/5) F0 √d0 h^{5/2}:
    /// central finite differences of the summed pair energies in x, y and θ.
    #[test]
    fn forces_are_minus_the_energy_gradient() {
        let law = ContactLaw { d0: 0.1, f0_sqrt_d0: 2e6 * 0.1f64.sqrt() };
        let mut c = pair_colony();
        let (e0, vl) = eval(&mut c, law);
        assert!(e0.contacts >= 2, "{}", e0.contacts);
        let energy_at = |c: &Colony| {
            let mut e = Evaluation::default();
            e.compute(c, &vl, law);
            e.energy()
        };
        let eps = 1e-7;
        for i in 0..c.len() {
            for k in 0..3 {
                let mut cp = c.clone();
                let mut cm = c.clone();
                let (p, m) = match k {
                    0 => (&mut cp.x[i], &mut cm.x[i]),
                    1 => (&mut cp.y[i], &mut cm.y[i]),
                    _ => (&mut cp.theta[i], &mut cm.theta[i]),
                };
                *p += eps;
                *m -= eps;
                let fd = -(energy_at(&cp) - energy_at(&cm)) / (2.0 * eps);
                let f = e0.force[i][k];
                assert!((fd - f).abs() < 1e-5 * f.abs().max(1.0), "cell {i} coord {k}: fd {fd} vs {f}");
            }
        }
    }

    /// Along the contact normal the curvature term vanishes, so the Gauss–Newton
    /// Hessian equals the true one there: compare H·v with the change of the force
    /// under a small displacement v along the normal (two rods, one contact).
    #[test]
    fn gauss_newton_hessian_matches_the_normal_stiffness() {
        let law = ContactLaw { d0: 0.1, f0_sqrt_d0: 2e6 * 0.1f64.sqrt() };
        let mut c = Colony::default();
        c.push(0.0, 0.0, 0.0, 1.0, 0.0, 0);
        c.push(0.0, 0.092, 0.0, 1.0, 0.0, 1);
        let (e0, vl) = eval(&mut c, law);
        assert_eq!(e0.contacts, 1);
        // move rod 1 along +y (the normal): v = (0,0,0, 0,eps,0)
        let eps = 1e-9;
        let v = vec![[0.0; 3], [0.0, eps, 0.0]];
        let zero = vec![[0.0; 3]; 2];
        assert_eq!(e0.pairs[0].kr, 0.0, "parallel centred rods exert no torque, so no kink term");
        let mut hv = vec![[0.0; 3]; 2];
        e0.apply(&vl, &zero, &v, &mut Vec::new(), &mut hv);
        let mut c2 = c.clone();
        c2.y[1] += eps;
        let mut e1 = Evaluation::default();
        e1.compute(&c2, &vl, law);
        for i in 0..2 {
            for k in 0..3 {
                let df = -(e1.force[i][k] - e0.force[i][k]);
                assert!((df - hv[i][k]).abs() < 1e-4 * hv[1][1].abs() + 1e-12, "{i} {k}: {df} vs {}", hv[i][k]);
            }
        }
        // and the value is the Hertz stiffness (3/2) F0 √d0 √h times the displacement
        let h: f64 = 0.1 - 0.092;
        assert!((hv[1][1] - 1.5 * law.f0_sqrt_d0 * h.sqrt() * eps).abs() < 1e-9 * hv[1][1].abs());
    }
}
