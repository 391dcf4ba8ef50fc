//! Outflow (open) boundaries: an axis-aligned box, each side optional; a cell whose centre
//! leaves it is removed at the end of the step (docs/MODEL.md, "Outflow boundaries"). This is
//! what an open end of a microfluidic channel does: cells pushed out of the chamber are
//! washed away. The walls that confine the channel are a separate stage.

use crate::strain::StrainError;
use serde::{Deserialize, Serialize};

/// The `[outflow]` table: the box x_min ≤ x ≤ x_max, y_min ≤ y ≤ y_max, each side optional
/// (absent: open to infinity on that side). Lengths in l0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outflow {
    pub x_min: Option<f64>,
    pub x_max: Option<f64>,
    pub y_min: Option<f64>,
    pub y_max: Option<f64>,
}

/// The keys of `[outflow]`, for `--help`.
pub const OUTFLOW_FIELDS: &[(&str, &str)] = &[
    ("x_min", "l0: a cell whose centre has x < x_min is removed (outflow). Optional"),
    ("x_max", "l0: a cell whose centre has x > x_max is removed. Optional"),
    ("y_min", "l0: a cell whose centre has y < y_min is removed. Optional"),
    ("y_max", "l0: a cell whose centre has y > y_max is removed. Optional; at least one of the four is required"),
];

fn invalid(field: impl Into<String>, value: impl std::fmt::Display, expected: impl Into<String>) -> StrainError {
    StrainError::Invalid { field: field.into(), value: value.to_string(), expected: expected.into() }
}

impl Outflow {
    /// Whether a centre at (x, y) is inside the box (on a side counts as inside).
    #[inline]
    pub fn contains(&self, x: f64, y: f64) -> bool {
        self.x_min.is_none_or(|b| x >= b)
            && self.x_max.is_none_or(|b| x <= b)
            && self.y_min.is_none_or(|b| y >= b)
            && self.y_max.is_none_or(|b| y <= b)
    }

    fn sides(&self) -> [(&'static str, Option<f64>); 4] {
        [("x_min", self.x_min), ("x_max", self.x_max), ("y_min", self.y_min), ("y_max", self.y_max)]
    }
}

/// Parse `[outflow]`, naming `outflow.key` in errors; ranges are [`validate`]'s.
pub fn from_toml(value: &toml::Value) -> Result<Outflow, StrainError> {
    let toml::Value::Table(t) = value else { return Err(invalid("outflow", value, "a table")) };
    let mut o = Outflow::default();
    for (key, v) in t {
        let field = format!("outflow.{key}");
        let x = match v {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            _ => {
                if OUTFLOW_FIELDS.iter().any(|f| f.0 == key) {
                    return Err(invalid(field, v, "a number"));
                }
                0.0
            }
        };
        match key.as_str() {
            "x_min" => o.x_min = Some(x),
            "x_max" => o.x_max = Some(x),
            "y_min" => o.y_min = Some(x),
            "y_max" => o.y_max = Some(x),
            _ => {
                let keys: Vec<&str> = OUTFLOW_FIELDS.iter().map(|f| f.0).collect();
                return Err(invalid(field, "(unknown key)", format!("one of: {}", keys.join(", "))));
            }
        }
    }
    Ok(o)
}

/// Every side finite, at least one side, and min < max on each axis with both.
pub fn validate(o: &Outflow) -> Result<(), StrainError> {
    for (name, side) in o.sides() {
        if let Some(b) = side {
            if !b.is_finite() {
                return Err(invalid(format!("outflow.{name}"), b, "a finite number"));
            }
        }
    }
    if o.sides().iter().all(|s| s.1.is_none()) {
        return Err(invalid("outflow", "(an empty table)", "at least one of x_min, x_max, y_min, y_max"));
    }
    for (lo, hi, axis) in [(o.x_min, o.x_max, "x"), (o.y_min, o.y_max, "y")] {
        if let (Some(a), Some(b)) = (lo, hi) {
            if a >= b {
                return Err(invalid(format!("outflow.{axis}_max"), b, format!("a number > {axis}_min = {a}")));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Outflow, StrainError> {
        let t: toml::Table = text.parse().unwrap();
        let o = from_toml(&t["outflow"])?;
        validate(&o)?;
        Ok(o)
    }

    #[test]
    fn a_box_parses_and_contains_what_it_should() {
        let o = parse("[outflow]\nx_min = -2\nx_max = 2.5").unwrap();
        assert_eq!(o, Outflow { x_min: Some(-2.0), x_max: Some(2.5), y_min: None, y_max: None });
        assert!(o.contains(0.0, 1e9) && o.contains(-2.0, 0.0) && o.contains(2.5, -3.0));
        assert!(!o.contains(-2.0 - 1e-12, 0.0) && !o.contains(2.6, 0.0));
        let o = parse("[outflow]\ny_max = 0").unwrap();
        assert!(o.contains(-1e9, 0.0) && !o.contains(0.0, 1e-300));
    }

    #[test]
    fn each_bad_box_names_its_key() {
        for (text, field, needle) in [
            ("outflow = 3", "`outflow`", "a table"),
            ("[outflow]", "`outflow`", "at least one"),
            ("[outflow]\nx_min = \"a\"", "`outflow.x_min`", "a number"),
            ("[outflow]\nz_min = 1", "`outflow.z_min`", "one of: x_min"),
            ("[outflow]\nx_min = nan", "`outflow.x_min`", "finite"),
            ("[outflow]\ny_max = inf", "`outflow.y_max`", "finite"),
            ("[outflow]\nx_min = 1\nx_max = 1", "`outflow.x_max`", "> x_min = 1"),
            ("[outflow]\ny_min = 2\ny_max = -2", "`outflow.y_max`", "> y_min = 2"),
        ] {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(field) && e.contains(needle), "{text}: {e}");
        }
    }
}
