//! The `[[walls]]` table: parsing (errors name `walls[k].key`), validation against the run's
//! rod diameter, and the geometry entry of run.json.

use super::Wall;
use colony_geometry::{cross, Vec2};

/// A wall table problem, naming the field and what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WallError {
    #[error("invalid value for `{field}`: {value} (expected {expected})")]
    Invalid { field: String, value: String, expected: String },
}

fn invalid(field: impl Into<String>, value: impl std::fmt::Display, expected: impl Into<String>) -> WallError {
    WallError::Invalid { field: field.into(), value: value.to_string(), expected: expected.into() }
}

/// The keys of each kind (the first is `kind`).
const KEYS: &[(&str, &[&str])] = &[
    ("segment", &["kind", "a", "b"]),
    ("line", &["kind", "point", "direction"]),
    ("circle", &["kind", "center", "radius", "inside"]),
    ("polygon", &["kind", "points"]),
];

fn point(field: &str, v: &toml::Value) -> Result<Vec2, WallError> {
    let num = |x: &toml::Value| match x {
        toml::Value::Float(f) if f.is_finite() => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    match v {
        toml::Value::Array(a) if a.len() == 2 => match (num(&a[0]), num(&a[1])) {
            (Some(x), Some(y)) => Ok([x, y]),
            _ => Err(invalid(field, v, "a point [x, y] of two finite numbers (l0)")),
        },
        _ => Err(invalid(field, v, "a point [x, y] of two finite numbers (l0)")),
    }
}

/// Parse the TOML value of `walls` (an array of tables), checking every key's name and type.
pub fn from_toml(value: &toml::Value) -> Result<Vec<Wall>, WallError> {
    let toml::Value::Array(entries) = value else {
        return Err(invalid("walls", value, "an array of tables ([[walls]] entries)"));
    };
    let mut out = Vec::with_capacity(entries.len());
    for (k, entry) in entries.iter().enumerate() {
        let field = |key: &str| format!("walls[{k}].{key}");
        let toml::Value::Table(t) = entry else {
            return Err(invalid(format!("walls[{k}]"), entry, "a table (a [[walls]] entry)"));
        };
        let kinds: Vec<&str> = KEYS.iter().map(|(n, _)| *n).collect();
        let kind = match t.get("kind") {
            Some(toml::Value::String(s)) if kinds.contains(&s.as_str()) => s.as_str(),
            Some(v) => return Err(invalid(field("kind"), v, format!("one of: {}", kinds.join(", ")))),
            None => return Err(invalid(field("kind"), "(none)", format!("one of: {}", kinds.join(", ")))),
        };
        let keys = KEYS.iter().find(|(n, _)| *n == kind).expect("a known kind").1;
        if let Some(key) = t.keys().find(|key| !keys.contains(&key.as_str())) {
            return Err(invalid(
                field(key),
                "(unknown key)",
                format!("with kind = \"{kind}\" one of: {}", keys.join(", ")),
            ));
        }
        let get = |key: &str| {
            t.get(key).ok_or_else(|| invalid(field(key), "(none)", format!("a value for kind = \"{kind}\"")))
        };
        let wall = match kind {
            "segment" => Wall::Segment { a: point(&field("a"), get("a")?)?, b: point(&field("b"), get("b")?)? },
            "line" => Wall::Line {
                point: point(&field("point"), get("point")?)?,
                direction: point(&field("direction"), get("direction")?)?,
            },
            "circle" => {
                let radius = match get("radius")? {
                    toml::Value::Float(f) => *f,
                    toml::Value::Integer(i) => *i as f64,
                    v => return Err(invalid(field("radius"), v, "a number (l0)")),
                };
                let inside = match t.get("inside") {
                    None => false,
                    Some(toml::Value::Boolean(b)) => *b,
                    Some(v) => return Err(invalid(field("inside"), v, "true or false")),
                };
                Wall::Circle { center: point(&field("center"), get("center")?)?, radius, inside }
            }
            _ => {
                let v = get("points")?;
                let toml::Value::Array(a) = v else {
                    return Err(invalid(field("points"), v, "an array of points [[x, y], ...]"));
                };
                let points = a.iter().map(|p| point(&field("points"), p)).collect::<Result<Vec<_>, _>>()?;
                Wall::Polygon { points }
            }
        };
        out.push(wall);
    }
    Ok(out)
}

/// The straight pieces of a wall as (a, b) end points, `None` for an infinite end (a line is
/// (point, point + direction) with both ends open).
fn straight_pieces(w: &Wall) -> Vec<(Vec2, Vec2, bool)> {
    match w {
        Wall::Segment { a, b } => vec![(*a, *b, false)],
        Wall::Line { point, direction } => {
            vec![(*point, [point[0] + direction[0], point[1] + direction[1]], true)]
        }
        Wall::Polygon { points } => {
            let n = points.len();
            (0..n).map(|i| (points[i], points[(i + 1) % n], false)).collect()
        }
        Wall::Circle { .. } => Vec::new(),
    }
}

/// Check the walls against the rod diameter d0: every shape well formed, and no two
/// parallel straight walls closer than d0 without touching (a channel no rod fits in).
pub fn validate(walls: &[Wall], d0: f64) -> Result<(), WallError> {
    for (k, w) in walls.iter().enumerate() {
        let field = |key: &str| format!("walls[{k}].{key}");
        let len = |a: Vec2, b: Vec2| ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let finite = |p: &Vec2| p[0].is_finite() && p[1].is_finite();
        match w {
            Wall::Segment { a, b } => {
                if !(finite(a) && finite(b)) || len(*a, *b) == 0.0 {
                    return Err(invalid(field("b"), format!("{b:?}"), format!("a point other than a = {a:?}")));
                }
            }
            Wall::Line { point, direction } => {
                if !(finite(point) && finite(direction)) || len([0.0, 0.0], *direction) == 0.0 {
                    return Err(invalid(field("direction"), format!("{direction:?}"), "a non-zero vector"));
                }
            }
            Wall::Circle { center, radius, inside } => {
                let least = if *inside { d0 } else { 0.0 };
                if !finite(center) || !radius.is_finite() || *radius <= least {
                    let what = if *inside {
                        format!("a finite number > d0 = {d0} l0 (a confinement narrower than a rod holds none)")
                    } else {
                        "a finite number > 0 (l0)".into()
                    };
                    return Err(invalid(field("radius"), radius, what));
                }
            }
            Wall::Polygon { points } => {
                if points.len() < 3 {
                    return Err(invalid(
                        field("points"),
                        format!("{} points", points.len()),
                        "at least 3 points (a closed polygon)",
                    ));
                }
                let n = points.len();
                if let Some(i) = (0..n).find(|&i| len(points[i], points[(i + 1) % n]) == 0.0) {
                    return Err(invalid(
                        field("points"),
                        format!("{:?} twice in a row", points[i]),
                        "distinct consecutive points",
                    ));
                }
                let area2: f64 = (0..n).map(|i| cross(points[i], points[(i + 1) % n])).sum();
                if area2 == 0.0 {
                    return Err(invalid(field("points"), "points of zero area", "a polygon with an area"));
                }
            }
        }
    }
    // a channel narrower than a rod: two parallel straight pieces of different walls less
    // than d0 apart (and not touching), side by side over some length
    let pieces: Vec<(usize, (Vec2, Vec2, bool))> =
        walls.iter().enumerate().flat_map(|(k, w)| straight_pieces(w).into_iter().map(move |p| (k, p))).collect();
    for (x, &(i, (a1, b1, inf1))) in pieces.iter().enumerate() {
        for &(j, (a2, b2, inf2)) in &pieces[x + 1..] {
            if i == j {
                continue;
            }
            let (d1, d2) = ([b1[0] - a1[0], b1[1] - a1[1]], [b2[0] - a2[0], b2[1] - a2[1]]);
            let (l1, l2) = (d1[0].hypot(d1[1]), d2[0].hypot(d2[1]));
            let u1 = [d1[0] / l1, d1[1] / l1];
            if cross(u1, [d2[0] / l2, d2[1] / l2]).abs() > 1e-9 {
                continue;
            }
            let gap = cross(u1, [a2[0] - a1[0], a2[1] - a1[1]]).abs();
            // extents along u1 overlap (an infinite line covers everything)
            let s = |p: Vec2| (p[0] - a1[0]) * u1[0] + (p[1] - a1[1]) * u1[1];
            let (lo2, hi2) = (s(a2).min(s(b2)), s(a2).max(s(b2)));
            let side_by_side = inf1 || inf2 || (hi2 > 0.0 && lo2 < l1);
            if gap > 0.0 && gap < d0 && side_by_side {
                return Err(invalid(
                    format!("walls[{j}]"),
                    format!("{gap} l0 from walls[{i}], parallel to it"),
                    format!("a channel at least a rod diameter d0 = {d0} l0 wide (no rod fits between them)"),
                ));
            }
        }
    }
    Ok(())
}

/// The walls as run.json's `geometry` entry (absolute coordinates in l0, one object per
/// wall with its kind, as the config names them), so analysis and figures can draw them.
pub fn geometry_json(walls: &[Wall]) -> serde_json::Value {
    let list: Vec<serde_json::Value> = walls
        .iter()
        .map(|w| match w {
            Wall::Segment { a, b } => serde_json::json!({"kind": "segment", "a": a, "b": b}),
            Wall::Line { point, direction } => {
                serde_json::json!({"kind": "line", "point": point, "direction": direction})
            }
            Wall::Circle { center, radius, inside } => {
                serde_json::json!({"kind": "circle", "center": center, "radius": radius, "inside": inside})
            }
            Wall::Polygon { points } => serde_json::json!({"kind": "polygon", "points": points}),
        })
        .collect();
    serde_json::json!({ "units": "l0", "walls": list })
}
