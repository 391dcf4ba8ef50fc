//! Linking points (defects) between frames into trajectories, and the motion
//! statistics of tracked defects.
//!
//! Linking follows the Crocker–Grier scheme as implemented by trackpy
//! (Crocker & Grier 1996; Allan et al., trackpy `link`): a point in frame f
//! may continue any trajectory whose last position is within
//! `max_displacement`; a trajectory not seen for up to `memory` frames may still
//! be continued (from its last position); trajectories and points that compete
//! for each other form a subnetwork, in which the assignment minimising the
//! summed squared displacement is chosen, a trajectory left unlinked costing
//! `max_displacement²` (trackpy's null candidate); unmatched points start new
//! trajectories. Subnetworks with more than `max_subnet` trajectories are
//! resolved greedily by increasing distance (trackpy raises an error instead).

use std::io::Write;

use crate::defects::Defect;
use crate::fields::Fields;

/// Linking parameters.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LinkParams {
    /// Largest distance a point may move between the frames it is seen in.
    /// Default 0.5 (= 5 d0 = half a division length at d0 = 0.1); choose it
    /// below half the typical defect spacing and above the motion per frame.
    pub max_displacement: f64,
    /// A trajectory may be missing in up to this many consecutive frames. Default 2.
    pub memory: usize,
    /// Largest subnetwork (number of competing trajectories) solved exactly. Default 30 (as trackpy).
    pub max_subnet: usize,
}

impl Default for LinkParams {
    fn default() -> Self {
        LinkParams { max_displacement: 0.5, memory: 2, max_subnet: 30 }
    }
}

/// One observation on a trajectory.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TrackPoint {
    /// Frame number (index into the input frames).
    pub frame: usize,
    /// Index of the point within its frame's input list.
    pub index: usize,
    pub x: f64,
    pub y: f64,
}

/// A trajectory: observations in increasing frame order.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Track {
    /// Unique id, assigned in order of creation (frame, then input order).
    pub id: usize,
    pub points: Vec<TrackPoint>,
}

/// Link points of successive frames (`frames[f]` = positions in frame f).
///
/// # Example
/// ```
/// use colony_analysis::tracking::{link, LinkParams};
/// let frames = vec![vec![[0.0, 0.0], [5.0, 0.0]], vec![[5.1, 0.0], [0.1, 0.0]]];
/// let tracks = link(&frames, &LinkParams::default());
/// assert_eq!(tracks.len(), 2);
/// assert_eq!(tracks[0].points[1].index, 1); // point (0.1, 0) continues track 0
/// ```
pub fn link(frames: &[Vec<[f64; 2]>], params: &LinkParams) -> Vec<Track> {
    let mut tracks: Vec<Track> = Vec::new();
    let max2 = params.max_displacement * params.max_displacement;
    for (f, pts) in frames.iter().enumerate() {
        // Candidate (distance², track, point) pairs among active tracks.
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (t, tr) in tracks.iter().enumerate() {
            let last = tr.points.last().expect("tracks are never empty");
            if f - last.frame > params.memory + 1 {
                continue;
            }
            for (p, q) in pts.iter().enumerate() {
                let d2 = (q[0] - last.x).powi(2) + (q[1] - last.y).powi(2);
                if d2 <= max2 {
                    pairs.push((d2, t, p));
                }
            }
        }
        let mut point_used = vec![false; pts.len()];
        for (t, p) in assign(&pairs, tracks.len(), pts.len(), max2, params.max_subnet) {
            point_used[p] = true;
            tracks[t].points.push(TrackPoint { frame: f, index: p, x: pts[p][0], y: pts[p][1] });
        }
        for (p, q) in pts.iter().enumerate() {
            if !point_used[p] {
                let id = tracks.len();
                tracks.push(Track { id, points: vec![TrackPoint { frame: f, index: p, x: q[0], y: q[1] }] });
            }
        }
    }
    tracks
}

/// Choose links among candidate `(d², track, point)` pairs: per connected
/// subnetwork, the assignment minimising Σ d² with `null_cost` per unlinked
/// track (exhaustive branch and bound, as trackpy's `SubnetLinker`).
fn assign(
    pairs: &[(f64, usize, usize)],
    ntracks: usize,
    npoints: usize,
    null_cost: f64,
    max_subnet: usize,
) -> Vec<(usize, usize)> {
    // Union–find over nodes: tracks 0..ntracks, points ntracks...
    let mut parent: Vec<usize> = (0..ntracks + npoints).collect();
    fn root(p: &mut [usize], mut a: usize) -> usize {
        while p[a] != a {
            p[a] = p[p[a]];
            a = p[a];
        }
        a
    }
    for &(_, t, p) in pairs {
        let (a, b) = (root(&mut parent, t), root(&mut parent, ntracks + p));
        if a != b {
            parent[a.max(b)] = a.min(b);
        }
    }
    // Candidates per track, sorted by distance then point.
    let mut cands: Vec<Vec<(f64, usize)>> = vec![Vec::new(); ntracks];
    for &(d2, t, p) in pairs {
        cands[t].push((d2, p));
    }
    for c in &mut cands {
        c.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    }
    let mut comps: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for (t, c) in cands.iter().enumerate() {
        if !c.is_empty() {
            let r = root(&mut parent, t);
            comps.entry(r).or_default().push(t);
        }
    }
    let mut links = Vec::new();
    for (_, mut sources) in comps {
        if sources.len() > max_subnet {
            // Greedy by increasing distance.
            let mut all: Vec<(f64, usize, usize)> =
                sources.iter().flat_map(|&t| cands[t].iter().map(move |&(d2, p)| (d2, t, p))).collect();
            all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
            let (mut ts, mut ps) = (std::collections::HashSet::new(), std::collections::HashSet::new());
            for (_, t, p) in all {
                if !ts.contains(&t) && !ps.contains(&p) {
                    ts.insert(t);
                    ps.insert(p);
                    links.push((t, p));
                }
            }
            continue;
        }
        // Fewest candidates first prunes best (trackpy's order); stable for determinism.
        sources.sort_by_key(|&t| cands[t].len());
        struct Search<'a> {
            sources: &'a [usize],
            cands: &'a [Vec<(f64, usize)>],
            null_cost: f64,
            taken: std::collections::HashSet<usize>,
            cur: Vec<Option<usize>>,
            cur_sum: f64,
            best: Option<Vec<Option<usize>>>,
            best_sum: f64,
        }
        fn recur(s: &mut Search, j: usize) {
            let t = s.sources[j];
            let opts: Vec<(Option<usize>, f64)> =
                s.cands[t].iter().map(|&(d2, p)| (Some(p), d2)).chain(std::iter::once((None, s.null_cost))).collect();
            for (p, cost) in opts {
                let sum = s.cur_sum + cost;
                if sum > s.best_sum {
                    return; // options are sorted by cost: the rest are worse
                }
                if let Some(p) = p {
                    if s.taken.contains(&p) {
                        continue;
                    }
                    s.taken.insert(p);
                }
                s.cur.push(p);
                s.cur_sum = sum;
                if j + 1 == s.sources.len() {
                    if sum < s.best_sum {
                        s.best_sum = sum;
                        s.best = Some(s.cur.clone());
                    }
                } else {
                    recur(s, j + 1);
                }
                s.cur_sum -= cost;
                s.cur.pop();
                if let Some(p) = p {
                    s.taken.remove(&p);
                }
            }
        }
        let mut search = Search {
            sources: &sources,
            cands: &cands,
            null_cost,
            taken: Default::default(),
            cur: Vec::new(),
            cur_sum: 0.0,
            best: None,
            best_sum: f64::INFINITY,
        };
        recur(&mut search, 0);
        for (k, p) in search.best.unwrap_or_default().into_iter().enumerate() {
            if let Some(p) = p {
                links.push((sources[k], p));
            }
        }
    }
    links
}

/// A defect trajectory (one charge).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DefectTrack {
    pub id: usize,
    pub charge: f64,
    /// `index` refers to the defect's position in its frame's list.
    pub points: Vec<TrackPoint>,
}

/// Link defects of each charge separately. Ids: +1/2 trajectories first
/// (0, 1, …), then −1/2 trajectories continue the numbering.
pub fn link_defects(frames: &[Vec<Defect>], params: &LinkParams) -> Vec<DefectTrack> {
    let mut out = Vec::new();
    for charge in [0.5, -0.5] {
        // Map per-charge indices back to the frame's full list.
        let idx: Vec<Vec<usize>> =
            frames.iter().map(|d| (0..d.len()).filter(|&k| d[k].charge == charge).collect()).collect();
        let pts: Vec<Vec<[f64; 2]>> =
            frames.iter().zip(&idx).map(|(d, ix)| ix.iter().map(|&k| [d[k].x, d[k].y]).collect()).collect();
        for tr in link(&pts, params) {
            let points = tr
                .points
                .into_iter()
                .map(|mut p| {
                    p.index = idx[p.frame][p.index];
                    p
                })
                .collect();
            out.push(DefectTrack { id: out.len(), charge, points });
        }
    }
    out
}

/// CSV header of [`write_tracks_csv`].
pub const TRACKS_CSV_HEADER: &str = "track,charge,frame,time,x,y";

/// Write trajectories as CSV, one row per observation (`times[frame]` gives the time).
pub fn write_tracks_csv<W: Write>(mut w: W, tracks: &[DefectTrack], times: &[f64]) -> std::io::Result<()> {
    writeln!(w, "{TRACKS_CSV_HEADER}")?;
    for t in tracks {
        for p in &t.points {
            let time = times.get(p.frame).copied().unwrap_or(f64::NAN);
            writeln!(w, "{},{},{},{},{},{}", t.id, t.charge, p.frame, time, p.x, p.y)?;
        }
    }
    Ok(())
}

/// One frame's defects and what their motion statistics need; built while
/// the frame's fields exist, so frames can be processed one at a time.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FrameDefects {
    pub time: f64,
    /// Colony centre of mass (origin of the radial direction).
    pub center: (f64, f64),
    pub defects: Vec<Defect>,
    /// Density-normalised velocity field at each defect core (bilinear), same order as `defects`.
    pub v_field: Vec<Option<[f64; 2]>>,
}

impl FrameDefects {
    /// Record `defects` of a frame, sampling `fields` (if given) at each core.
    pub fn new(time: f64, center: (f64, f64), defects: Vec<Defect>, fields: Option<&Fields>) -> Self {
        let v_field =
            defects.iter().map(|d| fields.and_then(|f| f.velocity_at(d.x, d.y)).map(|(a, b)| [a, b])).collect();
        FrameDefects { time, center, defects, v_field }
    }
}

/// [`link_defects`] on the defects of `frames`.
pub fn link_frames(frames: &[FrameDefects], params: &LinkParams) -> Vec<DefectTrack> {
    let lists: Vec<Vec<Defect>> = frames.iter().map(|f| f.defects.clone()).collect();
    link_defects(&lists, params)
}

/// Motion of one defect in one frame.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DefectMotion {
    pub track: usize,
    pub frame: usize,
    pub time: f64,
    pub charge: f64,
    pub x: f64,
    pub y: f64,
    /// Unit heading (+1/2 only).
    pub heading: Option<[f64; 2]>,
    /// Unit radial vector from the colony centre of mass (`None` at the centre).
    pub radial: Option<[f64; 2]>,
    /// Velocity from the trajectory: centred difference (r_{n+1} − r_{n−1})/(t_{n+1} − t_{n−1}),
    /// one-sided at the ends, `None` for single-frame tracks.
    pub v_track: Option<[f64; 2]>,
    /// Velocity field (density-normalised, bilinear) at the core.
    pub v_field: Option<[f64; 2]>,
    /// Heading angle relative to the radial direction, atan2(r̂ × p, r̂ · p) ∈ (−π, π].
    pub heading_angle: Option<f64>,
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

impl DefectMotion {
    /// |v| for the chosen estimate (`field = true`: velocity field).
    pub fn speed(&self, field: bool) -> Option<f64> {
        self.v(field).map(|v| v[0].hypot(v[1]))
    }
    /// v · r̂.
    pub fn v_radial(&self, field: bool) -> Option<f64> {
        Some(dot(self.v(field)?, self.radial?))
    }
    /// v · p (+1/2 only).
    pub fn v_heading(&self, field: bool) -> Option<f64> {
        Some(dot(self.v(field)?, self.heading?))
    }
    fn v(&self, field: bool) -> Option<[f64; 2]> {
        if field {
            self.v_field
        } else {
            self.v_track
        }
    }
}

/// Per-observation motion of tracked defects; `frames` are those the tracks were linked on.
pub fn defect_motion(tracks: &[DefectTrack], frames: &[FrameDefects]) -> Vec<DefectMotion> {
    let mut out = Vec::new();
    for tr in tracks {
        let n = tr.points.len();
        for (k, p) in tr.points.iter().enumerate() {
            let time = frames[p.frame].time;
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            let v_track = (a != b).then(|| {
                let (pa, pb) = (&tr.points[a], &tr.points[b]);
                let dt = frames[pb.frame].time - frames[pa.frame].time;
                [(pb.x - pa.x) / dt, (pb.y - pa.y) / dt]
            });
            let v_track = v_track.filter(|v| v[0].is_finite() && v[1].is_finite());
            let fi = &frames[p.frame];
            let v_field = fi.v_field[p.index];
            let (rx, ry) = (p.x - fi.center.0, p.y - fi.center.1);
            let rn = rx.hypot(ry);
            let radial = (rn > 0.0).then(|| [rx / rn, ry / rn]);
            let heading = fi.defects[p.index].heading;
            let heading_angle = match (radial, heading) {
                (Some(r), Some(h)) => Some((r[0] * h[1] - r[1] * h[0]).atan2(dot(r, h))),
                _ => None,
            };
            out.push(DefectMotion {
                track: tr.id,
                frame: p.frame,
                time,
                charge: tr.charge,
                x: p.x,
                y: p.y,
                heading,
                radial,
                v_track,
                v_field,
                heading_angle,
            });
        }
    }
    out
}

/// CSV header of [`write_motion_csv`].
pub const MOTION_CSV_HEADER: &str = "track,frame,time,charge,x,y,heading_x,heading_y,radial_x,radial_y,vx_track,vy_track,vx_field,vy_field,heading_angle";

/// Write motion rows as CSV (empty cells for undefined values).
pub fn write_motion_csv<W: Write>(mut w: W, rows: &[DefectMotion]) -> std::io::Result<()> {
    writeln!(w, "{MOTION_CSV_HEADER}")?;
    let opt2 = |v: Option<[f64; 2]>| match v {
        Some([a, b]) => format!("{a},{b}"),
        None => ",".to_string(),
    };
    for r in rows {
        let ang = r.heading_angle.map(|a| a.to_string()).unwrap_or_default();
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.track,
            r.frame,
            r.time,
            r.charge,
            r.x,
            r.y,
            opt2(r.heading),
            opt2(r.radial),
            opt2(r.v_track),
            opt2(r.v_field),
            ang
        )?;
    }
    Ok(())
}

/// A histogram with explicit bin edges (`counts[b]` counts edges[b] ≤ v < edges[b+1],
/// the last bin closed); `density[b]` = counts / (n · width), so it integrates to 1.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Histogram {
    pub edges: Vec<f64>,
    pub counts: Vec<u64>,
    pub density: Vec<f64>,
    /// Number of finite values and their mean (NaN when none).
    pub n: usize,
    pub mean: f64,
}

impl Histogram {
    /// `bins` equal bins over `range`, or over [min, max] of the finite values
    /// when `range` is `None`. Non-finite values are skipped; values outside `range` are
    /// not counted but do enter `n` and `mean`.
    pub fn new(values: &[f64], bins: usize, range: Option<(f64, f64)>) -> Histogram {
        let vals: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        let n = vals.len();
        let mean = if n > 0 { vals.iter().sum::<f64>() / n as f64 } else { f64::NAN };
        let bins = bins.max(1);
        let (lo, hi) = range.unwrap_or_else(|| {
            let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if n == 0 {
                (0.0, 1.0)
            } else if hi > lo {
                (lo, hi)
            } else {
                (lo - 0.5, lo + 0.5)
            }
        });
        let width = (hi - lo) / bins as f64;
        let edges: Vec<f64> = (0..=bins).map(|b| lo + b as f64 * width).collect();
        let mut counts = vec![0u64; bins];
        for v in &vals {
            if *v < lo || *v > hi {
                continue;
            }
            let b = (((v - lo) / width) as usize).min(bins - 1);
            counts[b] += 1;
        }
        let density = counts.iter().map(|&c| if n > 0 { c as f64 / (n as f64 * width) } else { 0.0 }).collect();
        Histogram { edges, counts, density, n, mean }
    }
    /// CSV with columns `bin_lo,bin_hi,count,density`.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        writeln!(w, "bin_lo,bin_hi,count,density")?;
        for b in 0..self.counts.len() {
            writeln!(w, "{},{},{},{}", self.edges[b], self.edges[b + 1], self.counts[b], self.density[b])?;
        }
        Ok(())
    }
}

/// The distributions of the seed's Fig. 4a–d for one charge.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MotionDistributions {
    pub charge: f64,
    pub speed_track: Histogram,
    pub speed_field: Histogram,
    pub radial_track: Histogram,
    pub radial_field: Histogram,
    /// v·p, +1/2 only (empty for −1/2).
    pub heading_track: Histogram,
    pub heading_field: Histogram,
    /// Heading angle relative to the radial direction, bins over [−π, π].
    pub heading_angle: Histogram,
}

/// Histograms (with `bins` bins over each quantity's range) of the motion of defects of `charge`.
pub fn motion_distributions(rows: &[DefectMotion], charge: f64, bins: usize) -> MotionDistributions {
    let sel: Vec<&DefectMotion> = rows.iter().filter(|r| r.charge == charge).collect();
    let h = |f: &dyn Fn(&DefectMotion) -> Option<f64>| -> Histogram {
        let v: Vec<f64> = sel.iter().filter_map(|r| f(r)).collect();
        Histogram::new(&v, bins, None)
    };
    let pi = std::f64::consts::PI;
    let angles: Vec<f64> = sel.iter().filter_map(|r| r.heading_angle).collect();
    MotionDistributions {
        charge,
        speed_track: h(&|r| r.speed(false)),
        speed_field: h(&|r| r.speed(true)),
        radial_track: h(&|r| r.v_radial(false)),
        radial_field: h(&|r| r.v_radial(true)),
        heading_track: h(&|r| r.v_heading(false)),
        heading_field: h(&|r| r.v_heading(true)),
        heading_angle: Histogram::new(&angles, bins, Some((-pi, pi))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subnetwork_minimises_total_squared_displacement() {
        // Tracks at x = 0 and x = 1; points at 0.6 and 1.7 (max displacement 1).
        // Greedy would give 1 → 0.6 (d² 0.16) and leave track 0 unlinked (cost 1):
        // total 1.16. The optimum links 0 → 0.6, 1 → 1.7: 0.36 + 0.49 = 0.85.
        let frames = vec![vec![[0.0, 0.0], [1.0, 0.0]], vec![[0.6, 0.0], [1.7, 0.0]]];
        let tracks = link(&frames, &LinkParams { max_displacement: 1.0, memory: 0, max_subnet: 30 });
        assert_eq!(tracks.len(), 2);
        assert_eq!(tracks[0].points[1].index, 0);
        assert_eq!(tracks[1].points[1].index, 1);
        // Forced to greedy (subnet limit 1), the same frames split into 3 tracks.
        let greedy = link(&frames, &LinkParams { max_displacement: 1.0, memory: 0, max_subnet: 1 });
        assert_eq!(greedy.len(), 3);
    }

    #[test]
    fn tracks_csv_rows() {
        let t = DefectTrack { id: 3, charge: -0.5, points: vec![TrackPoint { frame: 1, index: 0, x: 0.25, y: -1.0 }] };
        let mut buf = Vec::new();
        write_tracks_csv(&mut buf, &[t], &[0.0, 0.5]).unwrap();
        assert_eq!(String::from_utf8(buf).unwrap(), "track,charge,frame,time,x,y\n3,-0.5,1,0.5,0.25,-1\n");
    }

    #[test]
    fn histogram_counts_and_density() {
        let h = Histogram::new(&[0.0, 0.1, 0.5, 0.99, 1.0, f64::NAN], 2, Some((0.0, 1.0)));
        assert_eq!(h.counts, vec![2, 3]);
        assert_eq!(h.n, 5);
        assert!((h.mean - 2.59 / 5.0).abs() < 1e-12);
        let integral: f64 = h.density.iter().map(|d| d * 0.5).sum();
        assert!((integral - 1.0).abs() < 1e-12);
        let e = Histogram::new(&[], 3, None);
        assert_eq!(e.counts, vec![0, 0, 0]);
        assert!(e.mean.is_nan());
    }
}
