//! Contact forces and torques on every cell, deterministic in parallel.
//!
//! Two passes: (1) every pair of the Verlet list is evaluated independently
//! (parallel over pairs, results stored by pair index); (2) every cell sums
//! its own pair results in increasing pair index (parallel over cells). Each
//! sum has a fixed order, so the result is bit-identical for any thread count.

use crate::colony::Colony;
use crate::contact::{hertz_contact, may_touch, Contact, ContactLaw, RodGeom};
use crate::contact_smoothed::smoothed_contact;
use crate::neighbor::VerletList;
use crate::parallel::MIN_CHUNK;
use crate::walls::{WallTerm, Walls};
use rayon::prelude::*;

/// Forces, torques and the quantities the integrators need, per cell.
#[derive(Clone, Debug, Default)]
pub struct Forces {
    pub fx: Vec<f64>,
    pub fy: Vec<f64>,
    pub torque: Vec<f64>,
    /// Σ_j k_ij (μ_i + μ_j): the Gershgorin bound on the local relaxation rate,
    /// with k the contact stiffness and μ = 4/(ζ l) the largest mobility of a rod point.
    pub relax_rate: Vec<f64>,
    /// largest overlap h and the memory indices of its pair (if any pair touches)
    pub max_overlap: f64,
    pub max_overlap_pair: Option<[u32; 2]>,
    /// number of touching pairs
    pub contacts: usize,
    /// the deepest wall overlap, its cell (memory index) and wall (None: no cell touches a wall)
    pub max_wall_overlap: f64,
    pub max_wall_contact: Option<(u32, u32)>,
    pairs: Vec<Contact>,
    geom: Vec<RodGeom>,
    /// the walls ([`Forces::set_walls`]; none by default) and each cell's term from them
    walls: Walls,
    wall_terms: Vec<WallTerm>,
}

impl Forces {
    /// The walls every later evaluation includes (docs/MODEL.md, "Walls and obstacles").
    pub fn set_walls(&mut self, walls: Walls) {
        self.walls = walls;
    }

    /// Each cell's contact pressure p_i = Σ_j |F_ij| / l_i over its touching contacts (the force
    /// of a frictionless contact is normal), summed in the list's pair order; needs the forces
    /// of `list` on `c` ([`Forces::compute`]).
    pub fn pressure(&self, c: &Colony, list: &VerletList) -> Vec<f64> {
        (0..c.len())
            .into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|i| {
                let mut s = 0.0;
                for &e in &list.adj[list.adj_start[i] as usize..list.adj_start[i + 1] as usize] {
                    let pc = &self.pairs[(e >> 1) as usize];
                    if pc.overlap > 0.0 {
                        s += pc.force[0].hypot(pc.force[1]);
                    }
                }
                s / c.length[i]
            })
            .collect()
    }

    /// Evaluate all contacts of `list` on `c`. Buffers are reused between calls;
    /// parallel loops split only into chunks of at least [`MIN_CHUNK`] items, so a
    /// small colony runs inline on the calling thread.
    pub fn compute(&mut self, c: &Colony, list: &VerletList, law: ContactLaw) {
        let n = c.len();
        self.geom.resize(n, RodGeom::new(0.0, 0.0, 0.0, 0.0, law.d0));
        self.geom
            .par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .for_each(|(i, g)| *g = RodGeom::new(c.x[i], c.y[i], c.theta[i], c.length[i], law.d0));
        let geom = &self.geom;
        if !self.walls.is_empty() {
            let walls = &*self.walls;
            self.wall_terms.resize(n, WallTerm::default());
            self.wall_terms
                .par_iter_mut()
                .with_min_len(MIN_CHUNK)
                .enumerate()
                .for_each(|(i, t)| *t = walls.cell_term(&geom[i], law));
        } else {
            self.wall_terms.clear();
        }
        self.pairs.resize(list.pairs.len(), Contact::default());
        self.pairs.par_iter_mut().with_min_len(MIN_CHUNK).zip(list.pairs.par_iter()).for_each(|(out, p)| {
            let (a, b) = (&geom[p[0] as usize], &geom[p[1] as usize]);
            *out = if !may_touch(a, b, law.d0) {
                // most listed pairs are a skin apart: no force, and no closest points to find
                Contact::default()
            } else if law.phi_c > 0.0 {
                let pc = smoothed_contact(a, b, law.f0_sqrt_d0, law.d0, law.phi_c);
                Contact {
                    force: [pc.f[0], pc.f[1]],
                    torque_i: pc.f[2],
                    torque_j: pc.f[5],
                    overlap: pc.overlap,
                    stiffness: pc.stiffness,
                }
            } else {
                // the seed's law: the point contact alone (what smoothed_contact returns for φ_c = 0, without its Hessian terms)
                hertz_contact(a, b, law.f0_sqrt_d0, law.d0)
            };
        });
        let pairs = &self.pairs;
        let wall_terms = &self.wall_terms;
        for v in [&mut self.fx, &mut self.fy, &mut self.torque, &mut self.relax_rate] {
            v.resize(n, 0.0);
        }
        self.fx
            .par_iter_mut()
            .zip(self.fy.par_iter_mut())
            .zip(self.torque.par_iter_mut())
            .zip(self.relax_rate.par_iter_mut())
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .for_each(|(i, (((fx_o, fy_o), t_o), k_o))| {
                let (mut fx, mut fy, mut t, mut k) = (0.0, 0.0, 0.0, 0.0);
                let mi = 4.0 / c.length[i];
                for &e in &list.adj[list.adj_start[i] as usize..list.adj_start[i + 1] as usize] {
                    let pc = &pairs[(e >> 1) as usize];
                    if pc.overlap <= 0.0 {
                        continue;
                    }
                    let other = list.pairs[(e >> 1) as usize][1 - (e & 1) as usize] as usize;
                    if e & 1 == 0 {
                        fx += pc.force[0];
                        fy += pc.force[1];
                        t += pc.torque_i;
                    } else {
                        fx -= pc.force[0];
                        fy -= pc.force[1];
                        t += pc.torque_j;
                    }
                    k += pc.stiffness * (mi + 4.0 / c.length[other]);
                }
                // the walls last (a one-body term: the stiffness against an immovable body, μ_i alone)
                if let Some(w) = wall_terms.get(i).filter(|w| w.touching()) {
                    fx += w.f[0];
                    fy += w.f[1];
                    t += w.f[2];
                    k += w.stiffness * mi;
                }
                *fx_o = fx;
                *fy_o = fy;
                *t_o = t;
                *k_o = k;
            });
        // deterministic arg-max: largest overlap, ties to the lowest pair index
        let (best, contacts) = pairs
            .par_iter()
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .fold(
                || ((f64::NEG_INFINITY, usize::MAX), 0usize),
                |(b, cnt), (k, p)| {
                    if p.overlap > 0.0 {
                        let nb = if p.overlap > b.0 || (p.overlap == b.0 && k < b.1) { (p.overlap, k) } else { b };
                        (nb, cnt + 1)
                    } else {
                        (b, cnt)
                    }
                },
            )
            .reduce(
                || ((f64::NEG_INFINITY, usize::MAX), 0),
                |(a, ca), (b, cb)| {
                    let m = if b.0 > a.0 || (b.0 == a.0 && b.1 < a.1) { b } else { a };
                    (m, ca + cb)
                },
            );
        self.contacts = contacts;
        if contacts > 0 {
            self.max_overlap = best.0;
            self.max_overlap_pair = Some(list.pairs[best.1]);
        } else {
            self.max_overlap = 0.0;
            self.max_overlap_pair = None;
        }
        // the deepest wall contact, ties to the lowest cell index
        (self.max_wall_overlap, self.max_wall_contact) = (0.0, None);
        for (i, w) in self.wall_terms.iter().enumerate() {
            if w.touching() && (self.max_wall_contact.is_none() || w.overlap > self.max_wall_overlap) {
                (self.max_wall_overlap, self.max_wall_contact) = (w.overlap, Some((i as u32, w.wall)));
            }
        }
    }

    /// Each cell's wall term of the last evaluation (empty without walls).
    pub fn wall_terms(&self) -> &[WallTerm] {
        &self.wall_terms
    }

    /// Index of the first cell with a non-finite force or torque.
    pub fn first_non_finite(&self) -> Option<usize> {
        (0..self.fx.len()).find(|&i| !(self.fx[i].is_finite() && self.fy[i].is_finite() && self.torque[i].is_finite()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact_smoothed::smoothed_contact;
    use crate::rng::{uniform, Purpose};
    use colony_geometry::cross;

    fn dense_colony(n: usize) -> Colony {
        // rods on a jittered lattice denser than contact: many overlaps
        let mut c = Colony::default();
        let side = (n as f64).sqrt().ceil() as usize;
        for i in 0..n {
            let u = |k| uniform(5, i as u64, Purpose::Initial, k);
            let (gx, gy) = ((i % side) as f64, (i / side) as f64);
            c.push(gx * 0.5 + 0.1 * u(0), gy * 0.08 + 0.02 * u(1), 0.3 * (u(2) - 0.5), 0.5 + 0.5 * u(3), 1.0, i as u64);
        }
        c
    }

    #[test]
    fn total_force_and_angular_momentum_vanish() {
        let d0 = 0.1;
        let mut c = dense_colony(400);
        let mut vl = VerletList::default();
        vl.rebuild(&mut c, d0, 0.05);
        let mut f = Forces::default();
        let law = ContactLaw { d0, f0_sqrt_d0: 2e6 * d0.sqrt(), phi_c: 0.0 };
        f.compute(&c, &vl, law);
        assert!(f.contacts > 200, "{}", f.contacts);
        let scale: f64 = f.fx.iter().map(|v| v.abs()).sum::<f64>();
        let sx: f64 = f.fx.iter().sum();
        let sy: f64 = f.fy.iter().sum();
        let l: f64 = (0..c.len()).map(|i| cross([c.x[i], c.y[i]], [f.fx[i], f.fy[i]]) + f.torque[i]).sum();
        assert!(sx.abs() < 1e-12 * scale && sy.abs() < 1e-12 * scale, "{sx} {sy} {scale}");
        assert!(l.abs() < 1e-11 * scale * 20.0, "{l}");
    }

    /// Against a brute force over every pair of the colony (no list, no `may_touch` shortcut), for the seed's
    /// point law and the blended one: the same per-cell forces and torques, and the same contact count.
    #[test]
    fn forces_equal_the_all_pairs_sum() {
        let d0 = 0.1;
        for phi_c in [0.0, 0.02] {
            let mut c = dense_colony(300);
            let mut vl = VerletList::default();
            vl.rebuild(&mut c, d0, 0.05);
            let law = ContactLaw { d0, f0_sqrt_d0: 2e6 * d0.sqrt(), phi_c };
            let mut f = Forces::default();
            f.compute(&c, &vl, law);
            let geom: Vec<RodGeom> =
                (0..c.len()).map(|i| RodGeom::new(c.x[i], c.y[i], c.theta[i], c.length[i], d0)).collect();
            let (mut fx, mut fy, mut t, mut contacts) = (vec![0.0; c.len()], vec![0.0; c.len()], vec![0.0; c.len()], 0);
            for i in 0..c.len() {
                for j in i + 1..c.len() {
                    let pc = smoothed_contact(&geom[i], &geom[j], law.f0_sqrt_d0, d0, phi_c);
                    if pc.overlap > 0.0 {
                        contacts += 1;
                        (fx[i], fy[i], t[i]) = (fx[i] + pc.f[0], fy[i] + pc.f[1], t[i] + pc.f[2]);
                        (fx[j], fy[j], t[j]) = (fx[j] + pc.f[3], fy[j] + pc.f[4], t[j] + pc.f[5]);
                    }
                }
            }
            assert!(contacts > 200 && contacts == f.contacts, "{contacts} against {}", f.contacts);
            let scale = fx.iter().map(|v: &f64| v.abs()).fold(0.0, f64::max);
            for i in 0..c.len() {
                assert!((f.fx[i] - fx[i]).abs() <= 1e-9 * scale && (f.fy[i] - fy[i]).abs() <= 1e-9 * scale, "cell {i}");
                assert!((f.torque[i] - t[i]).abs() <= 1e-9 * scale, "cell {i}: {} against {}", f.torque[i], t[i]);
            }
        }
    }

    #[test]
    fn same_result_with_one_and_many_threads() {
        let d0 = 0.1;
        let run = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut c = dense_colony(3000);
                let mut vl = VerletList::default();
                vl.rebuild(&mut c, d0, 0.05);
                let mut f = Forces::default();
                f.compute(&c, &vl, ContactLaw { d0, f0_sqrt_d0: 2e6 * d0.sqrt(), phi_c: 0.0 });
                (f.fx, f.fy, f.torque, f.max_overlap)
            })
        };
        let a = run(1);
        let b = run(3);
        assert!(a.0.iter().zip(&b.0).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert!(a.2.iter().zip(&b.2).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_eq!(a.3.to_bits(), b.3.to_bits());
    }
}
