//! The single-labelling raster `contact_line` had before the labellings were measured together
//! (kept verbatim as the reference that [`super::contact_lines`] must reproduce bit for bit).

use super::{Contact, InterfaceError, MAX_POINTS};
use crate::neighbors::{backbone, backbone_bounds};
use crate::snapshot::Snapshot;
use colony_geometry::distance_point_segment;

pub fn contact_line_reference(snap: &Snapshot, labels: &[u32], spacing: f64) -> Result<Contact, InterfaceError> {
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(InterfaceError::BadSpacing(spacing));
    }
    if labels.len() != snap.rods.len() {
        return Err(InterfaceError::LabelCount { given: labels.len(), rods: snap.rods.len() });
    }
    if let Some(rod) = labels.iter().position(|&l| l > 1) {
        return Err(InterfaceError::BadLabel { rod, label: labels[rod] });
    }
    if let Some(i) = snap
        .rods
        .iter()
        .position(|r| !(r.x.is_finite() && r.y.is_finite() && r.theta.is_finite() && r.length.is_finite()))
    {
        return Err(InterfaceError::NonFinite(i));
    }
    let h = spacing;
    let empty = Contact { c_by: 0.0, a_b: 0.0, a_y: 0.0, spacing: h };
    if snap.rods.is_empty() {
        return Ok(empty);
    }
    let radius = 0.5 * snap.diameter;
    // Distances are kept exactly up to `cap` and clamped beyond: enough for every
    // corner of a square that the zero set of φ crosses inside the colony.
    let cap = radius + 3.0 * h;
    debug_assert!(cap > radius + h);
    let bbs: Vec<_> = (0..snap.rods.len()).map(|i| backbone(snap, i)).collect();
    let (x0, y0, x1, y1) = backbone_bounds(bbs.iter().copied());
    let (x0, y0) = (x0 - cap, y0 - cap);
    let nx = ((x1 + cap - x0) / h).ceil() as usize + 1;
    let ny = ((y1 + cap - y0) / h).ceil() as usize + 1;
    if nx.saturating_mul(ny) > MAX_POINTS {
        return Err(InterfaceError::TooLarge { nx, ny, limit: MAX_POINTS });
    }
    let mut dist = [vec![cap as f32; nx * ny], vec![cap as f32; nx * ny]];
    for (&(a, b), &lab) in bbs.iter().zip(labels) {
        let buf = &mut dist[lab as usize];
        let i_lo = ((a[0].min(b[0]) - cap - x0) / h).floor().max(0.0) as usize;
        let i_hi = (((a[0].max(b[0]) + cap - x0) / h).ceil() as usize).min(nx - 1);
        let j_lo = ((a[1].min(b[1]) - cap - y0) / h).floor().max(0.0) as usize;
        let j_hi = (((a[1].max(b[1]) + cap - y0) / h).ceil() as usize).min(ny - 1);
        for j in j_lo..=j_hi {
            let y = y0 + j as f64 * h;
            let row = &mut buf[j * nx..(j + 1) * nx];
            for (i, slot) in row.iter_mut().enumerate().take(i_hi + 1).skip(i_lo) {
                let d = distance_point_segment([x0 + i as f64 * h, y], a, b) as f32;
                if d < *slot {
                    *slot = d;
                }
            }
        }
    }
    let [db, dy] = dist;
    let r32 = radius as f32;
    let inside = |k: usize| db[k].min(dy[k]) < r32;
    // Coverage of the cell around each point. Outside the colony,
    // ψ = min(d_B, d_Y) − d0/2 is the exact distance to it, and a cell of side h
    // whose centre is at signed distance ψ from a straight edge is 1/2 − ψ/h
    // covered (exact for edges along a grid axis, unbiased over offsets
    // otherwise). Inside, −ψ is only a lower bound on the depth where rods
    // overlap, so the ramp is used only for points with a 4-neighbour outside
    // (every point within h/2 inside a straight edge has one); others count 1.
    // Points equidistant from both colours (a grid row on a symmetric
    // interface) count half to each, so neither colour is favoured.
    let (mut nb, mut ny_pts) = (0.0f64, 0.0f64);
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            let psi = (db[k].min(dy[k]) - r32) as f64;
            let ramp = (0.5 - psi / h).clamp(0.0, 1.0);
            let w = if psi >= 0.0 {
                ramp
            } else {
                let edge = i == 0
                    || j == 0
                    || i + 1 == nx
                    || j + 1 == ny
                    || !inside(k - 1)
                    || !inside(k + 1)
                    || !inside(k - nx)
                    || !inside(k + nx);
                if edge {
                    ramp
                } else {
                    1.0
                }
            };
            if w == 0.0 {
                continue;
            }
            match db[k].partial_cmp(&dy[k]) {
                Some(std::cmp::Ordering::Less) => nb += w,
                Some(std::cmp::Ordering::Greater) => ny_pts += w,
                _ => {
                    nb += 0.5 * w;
                    ny_pts += 0.5 * w
                }
            }
        }
    }
    let mut length = 0.0;
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let k = [j * nx + i, j * nx + i + 1, (j + 1) * nx + i + 1, (j + 1) * nx + i];
            if !k.iter().all(|&k| inside(k)) {
                continue;
            }
            let phi = k.map(|k| (db[k] - dy[k]) as f64);
            length += square_length(phi) * h;
        }
    }
    Ok(Contact { c_by: length, a_b: nb * h * h, a_y: ny_pts * h * h, spacing: h })
}

/// Length (in units of the square's side) of the zero set of the bilinear
/// interpolant's marching-squares approximation in one unit square. Corners
/// counter-clockwise from (0,0): φ0 (0,0), φ1 (1,0), φ2 (1,1), φ3 (0,1).
/// "Negative" means φ < 0 (blue side); φ = 0 counts as non-negative.
fn square_length(phi: [f64; 4]) -> f64 {
    let neg = phi.map(|v| v < 0.0);
    let corner = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    // Crossing point on edge e (corner e → corner e+1), if its ends differ in sign.
    let cross = |e: usize| -> Option<(f64, f64)> {
        let (a, b) = (e, (e + 1) % 4);
        (neg[a] != neg[b]).then(|| {
            let t = phi[a] / (phi[a] - phi[b]);
            let (pa, pb) = (corner[a], corner[b]);
            (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1))
        })
    };
    let pts: [Option<(f64, f64)>; 4] = [cross(0), cross(1), cross(2), cross(3)];
    let dist = |p: (f64, f64), q: (f64, f64)| ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt();
    let found: Vec<(f64, f64)> = pts.iter().flatten().copied().collect();
    match found.len() {
        2 => dist(found[0], found[1]),
        4 => {
            // Saddle: corners 0 and 2 share a sign. If the centre has that sign too,
            // 0 and 2 are joined and the lines cut off corners 1 and 3.
            let centre_neg = phi.iter().sum::<f64>() < 0.0;
            let (p0, p1, p2, p3) = (found[0], found[1], found[2], found[3]);
            if centre_neg == neg[0] {
                dist(p0, p1) + dist(p2, p3)
            } else {
                dist(p3, p0) + dist(p1, p2)
            }
        }
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    //! [`super::super::contact_lines`] against this reference, to the bit, on colonies built
    //! to exercise every branch: dense random packings, rods shorter than d0 (point
    //! backbones), rods on the grid's axes at grid positions (exact distance ties between
    //! rods of different colours), clustered and uniform labellings, more labellings than one
    //! group holds, and several spacings.
    use super::contact_line_reference;
    use crate::alleles::splitmix64;
    use crate::interface::{contact_line, contact_lines};
    use crate::{Rod, Snapshot};

    struct Rng(u64);
    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 = splitmix64(self.0);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn random_colony(seed: u64, n: usize, radius: f64) -> Snapshot {
        let mut g = Rng(seed);
        let rods = (0..n)
            .map(|_| {
                let (r, a) = (radius * g.unit().sqrt(), std::f64::consts::TAU * g.unit());
                Rod::new(r * a.cos(), r * a.sin(), std::f64::consts::PI * g.unit(), 0.05 + 1.1 * g.unit())
            })
            .collect();
        Snapshot::new(rods, 0.1, 0.0)
    }

    /// Rods along x and y on a lattice of spacing 0.1 (= d0, twice the raster step 0.05 used
    /// with it): many raster points lie exactly halfway between two backbones.
    fn lattice_colony() -> Snapshot {
        let mut rods = Vec::new();
        for a in 0..6 {
            for b in 0..4 {
                rods.push(Rod::new(a as f64 * 0.1, b as f64 * 0.5, 0.0, 0.5));
                rods.push(Rod::new(0.8 + b as f64 * 0.1, a as f64 * 0.2, std::f64::consts::FRAC_PI_2, 0.3));
            }
        }
        rods.push(Rod::new(0.3, -0.3, 0.0, 0.05));
        rods.push(Rod::new(0.4, -0.3, 0.0, 0.05));
        Snapshot::new(rods, 0.1, 0.0)
    }

    fn labellings(s: &Snapshot, seed: u64, count: usize) -> Vec<Vec<u32>> {
        let n = s.rods.len();
        let mut out = vec![vec![0; n], vec![1; n]];
        let mut g = Rng(seed);
        while out.len() < count {
            let k = out.len();
            out.push(if k % 2 == 0 {
                (0..n).map(|_| (g.unit() < 0.5) as u32).collect()
            } else {
                // clustered: by the side of a random line
                let (a, c) = (std::f64::consts::TAU * g.unit(), g.unit() - 0.5);
                s.rods.iter().map(|r| ((r.x * a.cos() + r.y * a.sin()) > c) as u32).collect()
            });
        }
        out.truncate(count);
        out
    }

    fn check(s: &Snapshot, labels: &[Vec<u32>], spacing: f64) {
        let refs: Vec<&[u32]> = labels.iter().map(|l| l.as_slice()).collect();
        let got = contact_lines(s, &refs, spacing).unwrap();
        assert_eq!(got.len(), labels.len());
        for (m, (l, c)) in labels.iter().zip(&got).enumerate() {
            let want = contact_line_reference(s, l, spacing).unwrap();
            let bits = |c: &crate::interface::Contact| [c.c_by, c.a_b, c.a_y].map(f64::to_bits);
            assert_eq!(bits(c), bits(&want), "labelling {m}, spacing {spacing}: {c:?} against {want:?}");
            assert_eq!(contact_line(s, l, spacing).unwrap(), want);
        }
    }

    #[test]
    fn every_labelling_is_the_reference_to_the_bit() {
        for (seed, n, radius) in [(1, 40, 0.6), (2, 300, 1.2), (3, 5, 0.1), (4, 1, 0.0)] {
            let s = random_colony(seed, n, radius);
            for spacing in [0.02, 0.013, 0.05] {
                check(&s, &labellings(&s, seed + 10, 7), spacing);
            }
        }
    }

    #[test]
    fn exact_ties_between_colours_match_the_reference() {
        let s = lattice_colony();
        for spacing in [0.05, 0.025, 0.02] {
            check(&s, &labellings(&s, 5, 9), spacing);
        }
        // The ties are there: some point is halfway between a blue and a yellow rod.
        let alternating: Vec<u32> = (0..s.rods.len()).map(|i| (i % 2) as u32).collect();
        check(&s, &[alternating], 0.05);
    }

    #[test]
    fn square_length_is_the_reference_to_the_bit() {
        let mut g = Rng(11);
        let mut saddles = 0;
        for k in 0..200_000 {
            let phi: [f64; 4] = std::array::from_fn(|_| match k % 5 {
                0 => (g.unit() - 0.5) * 0.2,
                1 => [0.0, -0.01, 0.01, 0.03][(g.unit() * 4.0) as usize],
                _ => ((g.unit() - 0.5) * 1e3).round() * 1e-4,
            });
            let (got, want) = (crate::interface::square_length(phi), super::square_length(phi));
            assert_eq!(got.to_bits(), want.to_bits(), "phi {phi:?}");
            saddles += (phi[0] < 0.0 && phi[2] < 0.0 && phi[1] >= 0.0 && phi[3] >= 0.0) as usize;
        }
        assert!(saddles > 1000, "{saddles} saddles");
    }

    #[test]
    fn more_labellings_than_one_group() {
        let s = random_colony(7, 60, 0.7);
        check(&s, &labellings(&s, 8, 70), 0.02);
    }

    #[test]
    fn errors_are_those_of_one_labelling() {
        let s = random_colony(9, 3, 0.2);
        let (good, short, bad) = (vec![0, 1, 0], vec![0, 1], vec![0, 2, 1]);
        for l in [&short, &bad] {
            let one = contact_line_reference(&s, l, 0.02).unwrap_err();
            assert_eq!(contact_lines(&s, &[&good, l], 0.02).unwrap_err(), one);
        }
        assert!(contact_lines(&s, &[], 0.02).unwrap().is_empty());
    }
}
