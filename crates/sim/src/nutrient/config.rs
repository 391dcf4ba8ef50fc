//! The `[nutrient]` table: parameters of the nutrient field and its coupling to growth
//! (docs/MODEL.md, "Nutrient-limited growth"). Absent, or `enabled = false`: no field, today's
//! model bit for bit.

use crate::strain::StrainError;
use serde::{Deserialize, Serialize};

/// The nutrient field's parameters (units: lengths l0, time l0/g, concentration any unit, the
/// same for `c_inf` and `half_saturation`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Nutrient {
    /// D (l0²·g/l0)
    pub diffusion: f64,
    /// c∞, the reservoir's concentration
    pub c_inf: f64,
    /// K, the Monod half-saturation concentration
    pub half_saturation: f64,
    /// Y: length grown per unit nutrient taken up (a cell growing at dl/dt takes up (dl/dt)/Y)
    #[serde(rename = "yield")]
    pub growth_yield: f64,
    /// grid spacing h (l0)
    pub spacing: f64,
    /// the reservoir circle's distance beyond the colony's farthest rod tip (l0)
    pub margin: f64,
    /// write the field every this many frames
    pub output_every: u64,
    /// the field solve's tolerance: largest node flux imbalance relative to D·c∞
    pub tolerance: f64,
    /// solve the field at every this many steps (1: every step); between solves the cells sample
    /// the last solution where they are (docs/MODEL.md, "Solving less often"). A run.json written
    /// before the key existed reads as 1
    #[serde(default = "one")]
    pub solve_every: u64,
}

fn one() -> u64 {
    1
}

impl Default for Nutrient {
    fn default() -> Nutrient {
        Nutrient {
            diffusion: 100.0,
            c_inf: 1.0,
            half_saturation: 0.5,
            growth_yield: 1.0,
            spacing: 0.25,
            margin: 3.0,
            output_every: 10,
            tolerance: 1e-9,
            solve_every: 1,
        }
    }
}

/// The keys of `[nutrient]`, for `--help` (name, unit, help).
pub const NUTRIENT_FIELDS: &[(&str, &str, &str)] = &[
    ("enabled", "", "true: the field is solved and limits growth; false (or no table): today's model, bit for bit. Default true when the table is given"),
    ("diffusion", "l0²·g/l0", "diffusion constant D of the nutrient. Range > 0. Default 100"),
    ("c_inf", "conc.", "the reservoir's concentration c∞ (on every node beyond the reservoir circle). Range > 0. Default 1"),
    ("half_saturation", "conc.", "Monod half-saturation K: growth rate × c/(K + c), uptake the same. Range > 0. Default 0.5"),
    ("yield", "l0/conc.·l0²", "Y: length grown per unit nutrient taken up (a cell takes up (dl/dt)/Y). Range > 0. Default 1"),
    ("spacing", "l0", "grid spacing h. Range [d0/4, 2]. Default 0.25"),
    ("margin", "l0", "the reservoir circle lies this far beyond the colony's farthest rod tip. Range ≥ 2·spacing. Default 3"),
    ("output_every", "frames", "write nutrient/NNNNNN.npy (+ .json) every this many frames (0: never). Default 10"),
    ("tolerance", "", "field solve: largest node flux imbalance relative to D·c∞. Range [1e-14, 1e-3]. Default 1e-9"),
    ("solve_every", "steps", "solve the field at every this many steps; between solves each cell samples the last solution where it is (quasi-static lag, docs/MODEL.md \"Solving less often\"). Range 1..=1000. Default 1 (every step)"),
];

fn invalid(field: &str, value: impl std::fmt::Display, expected: impl Into<String>) -> StrainError {
    StrainError::Invalid { field: format!("nutrient.{field}"), value: value.to_string(), expected: expected.into() }
}

/// Parse `[nutrient]`; `None` when `enabled = false`. Errors name `nutrient.key`.
pub fn from_toml(value: &toml::Value) -> Result<Option<Nutrient>, StrainError> {
    let toml::Value::Table(t) = value else {
        return Err(StrainError::Invalid {
            field: "nutrient".into(),
            value: value.to_string(),
            expected: "a table".into(),
        });
    };
    if let Some(k) = t.keys().find(|k| !NUTRIENT_FIELDS.iter().any(|f| f.0 == k.as_str())) {
        let keys: Vec<&str> = NUTRIENT_FIELDS.iter().map(|f| f.0).collect();
        return Err(invalid(k, "(unknown key)", format!("one of: {}", keys.join(", "))));
    }
    let enabled = match t.get("enabled") {
        None => true,
        Some(toml::Value::Boolean(b)) => *b,
        Some(v) => return Err(invalid("enabled", v, "true or false")),
    };
    let mut n = Nutrient::default();
    let num = |k: &str, into: &mut f64| -> Result<(), StrainError> {
        match t.get(k) {
            None => Ok(()),
            Some(toml::Value::Float(x)) => {
                *into = *x;
                Ok(())
            }
            Some(toml::Value::Integer(i)) => {
                *into = *i as f64;
                Ok(())
            }
            Some(v) => Err(invalid(k, v, "a number")),
        }
    };
    num("diffusion", &mut n.diffusion)?;
    num("c_inf", &mut n.c_inf)?;
    num("half_saturation", &mut n.half_saturation)?;
    num("yield", &mut n.growth_yield)?;
    num("spacing", &mut n.spacing)?;
    num("margin", &mut n.margin)?;
    num("tolerance", &mut n.tolerance)?;
    match t.get("output_every") {
        None => {}
        Some(toml::Value::Integer(i)) if *i >= 0 => n.output_every = *i as u64,
        Some(v) => return Err(invalid("output_every", v, "a non-negative integer")),
    }
    match t.get("solve_every") {
        None => {}
        Some(toml::Value::Integer(i)) if (1..=1000).contains(i) => n.solve_every = *i as u64,
        Some(v) => return Err(invalid("solve_every", v, "an integer in 1..=1000")),
    }
    Ok(enabled.then_some(n))
}

/// Check every range against this run's rod diameter d0; the first violation is reported.
pub fn validate(n: &Nutrient, d0: f64) -> Result<(), StrainError> {
    let pos = |v: f64| v.is_finite() && v > 0.0;
    let check = |ok: bool, k: &str, v: f64, e: &str| if ok { Ok(()) } else { Err(invalid(k, v, e)) };
    check(pos(n.diffusion), "diffusion", n.diffusion, "a finite number > 0")?;
    check(pos(n.c_inf), "c_inf", n.c_inf, "a finite number > 0")?;
    check(pos(n.half_saturation), "half_saturation", n.half_saturation, "a finite number > 0")?;
    check(pos(n.growth_yield), "yield", n.growth_yield, "a finite number > 0")?;
    check(
        n.spacing.is_finite() && n.spacing >= 0.25 * d0 && n.spacing <= 2.0,
        "spacing",
        n.spacing,
        &format!("a number in [d0/4 = {}, 2] l0", 0.25 * d0),
    )?;
    check(
        n.margin.is_finite() && n.margin >= 2.0 * n.spacing,
        "margin",
        n.margin,
        &format!("a finite number ≥ 2·spacing = {} (the kernel must not reach the reservoir)", 2.0 * n.spacing),
    )?;
    check(
        n.tolerance.is_finite() && (1e-14..=1e-3).contains(&n.tolerance),
        "tolerance",
        n.tolerance,
        "a number in [1e-14, 1e-3]",
    )?;
    if !(1..=1000).contains(&n.solve_every) {
        return Err(invalid("solve_every", n.solve_every, "an integer in 1..=1000"));
    }
    Ok(())
}
