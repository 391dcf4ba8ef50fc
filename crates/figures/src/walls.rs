//! Walls and obstacles of a run (run.json's `geometry`, docs/OUTPUT.md) as polylines in the
//! colony's plane, for the rod maps.

use serde_json::Value;

/// One polyline (xs, ys) in l0.
pub type Polyline = (Vec<f64>, Vec<f64>);

/// Points on a circle's polyline (the map is a few hundred pixels wide).
const CIRCLE_POINTS: usize = 181;

fn point(v: &Value) -> Option<(f64, f64)> {
    Some((v.get(0)?.as_f64()?, v.get(1)?.as_f64()?))
}

/// The walls of `geometry` as polylines; an infinite line becomes the segment of it that
/// spans the region `lim` = (x0, x1, y0, y1) (and beyond: the map clips it). An entry that
/// cannot be read is skipped (the map is drawn without it).
pub fn polylines(geometry: Option<&Value>, lim: (f64, f64, f64, f64)) -> Vec<Polyline> {
    let Some(walls) = geometry.and_then(|g| g.get("walls")).and_then(|w| w.as_array()) else {
        return Vec::new();
    };
    let span = (lim.1 - lim.0).hypot(lim.3 - lim.2);
    let (cx, cy) = (0.5 * (lim.0 + lim.1), 0.5 * (lim.2 + lim.3));
    let mut out = Vec::new();
    for w in walls {
        let line: Option<Polyline> = match w.get("kind").and_then(|k| k.as_str()) {
            Some("segment") => (|| {
                let (a, b) = (point(w.get("a")?)?, point(w.get("b")?)?);
                Some((vec![a.0, b.0], vec![a.1, b.1]))
            })(),
            Some("line") => (|| {
                let (p, d) = (point(w.get("point")?)?, point(w.get("direction")?)?);
                let len = d.0.hypot(d.1);
                if len == 0.0 {
                    return None;
                }
                let u = (d.0 / len, d.1 / len);
                // the foot of the region's centre on the line, ± the region's diagonal
                let s = (cx - p.0) * u.0 + (cy - p.1) * u.1;
                let m = (p.0 + s * u.0, p.1 + s * u.1);
                Some((vec![m.0 - span * u.0, m.0 + span * u.0], vec![m.1 - span * u.1, m.1 + span * u.1]))
            })(),
            Some("circle") => (|| {
                let (o, r) = (point(w.get("center")?)?, w.get("radius")?.as_f64()?);
                let t = |k: usize| std::f64::consts::TAU * k as f64 / (CIRCLE_POINTS - 1) as f64;
                Some((
                    (0..CIRCLE_POINTS).map(|k| o.0 + r * t(k).cos()).collect(),
                    (0..CIRCLE_POINTS).map(|k| o.1 + r * t(k).sin()).collect(),
                ))
            })(),
            Some("polygon") => (|| {
                let pts: Vec<(f64, f64)> = w.get("points")?.as_array()?.iter().map(point).collect::<Option<_>>()?;
                let first = *pts.first()?;
                let closed = pts.iter().chain(std::iter::once(&first));
                Some((closed.clone().map(|p| p.0).collect(), closed.map(|p| p.1).collect()))
            })(),
            _ => None,
        };
        out.extend(line);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_becomes_a_polyline() {
        let g = serde_json::json!({"units": "l0", "walls": [
            {"kind": "segment", "a": [0.0, 0.0], "b": [1.0, 2.0]},
            {"kind": "line", "point": [0.0, -1.0], "direction": [2.0, 0.0]},
            {"kind": "circle", "center": [1.0, 1.0], "radius": 0.5, "inside": false},
            {"kind": "polygon", "points": [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]},
            {"kind": "spiral"}
        ]});
        let p = polylines(Some(&g), (-2.0, 2.0, -2.0, 2.0));
        assert_eq!(p.len(), 4);
        assert_eq!(p[0], (vec![0.0, 1.0], vec![0.0, 2.0]));
        // the line y = −1 spans the region's diagonal either side of x = 0
        let d = 32f64.sqrt();
        assert_eq!(p[1], (vec![-d, d], vec![-1.0, -1.0]));
        assert_eq!(p[2].0.len(), CIRCLE_POINTS);
        assert!(p[2].0.iter().zip(&p[2].1).all(|(x, y)| ((x - 1.0).hypot(y - 1.0) - 0.5).abs() < 1e-12));
        assert_eq!(p[3], (vec![0.0, 1.0, 1.0, 0.0], vec![0.0, 0.0, 1.0, 0.0]));
        assert!(polylines(None, (-1.0, 1.0, -1.0, 1.0)).is_empty());
    }
}
