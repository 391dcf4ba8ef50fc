//! Run parameters: one flat table, readable from TOML, every field validated.
//!
//! Units: lengths in l0 (the division length), time in l0/g, with g the mean
//! growth rate and ζ the friction coefficient set to 1. The table below
//! ([`FIELDS`]) is the single source of the documentation the command line
//! shows, so `colony run --help` and the config file cannot drift apart.

use crate::strain::{self, Strain, StrainError, Traits};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Which integrator advances the mechanics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Forward Euler with an adaptive, stability-bounded step (the reference).
    Explicit,
    /// Backward Euler (L-stable), each step a minimisation solved by Newton–CG;
    /// step bounded by accuracy (growth per step), not stability.
    Implicit,
}

/// The initial condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialKind {
    /// One rod of length l0/2 at the origin along x.
    Single,
    /// A disk of rods with θ = +φ/2 (an isolated +1/2 defect).
    PlusHalfDefect,
    /// A disk of rods with θ = −φ/2 (an isolated −1/2 defect).
    MinusHalfDefect,
    /// Rods read from `initial_csv` (columns x, y, theta, length).
    Csv,
}

/// All parameters of a run. See [`FIELDS`] for units, defaults and ranges.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    pub aspect_ratio: f64,
    pub stiffness_ratio: f64,
    pub max_cells: u64,
    pub max_time: f64,
    pub seed: u64,
    pub frame_interval: f64,
    pub checkpoint_every: u64,
    pub division_noise: f64,
    pub integrator: IntegratorKind,
    pub initial: InitialKind,
    pub initial_csv: Option<PathBuf>,
    pub defect_radius: f64,
    pub dt_max: f64,
    pub stability_factor: f64,
    pub max_displacement: f64,
    pub skin: f64,
    pub max_overlap: f64,
    pub implicit_growth_per_step: f64,
    pub implicit_tolerance: f64,
    pub implicit_max_iterations: u64,
    /// None: the integrator's default ([`Params::blend_angle`]). (No `skip_serializing_if`:
    /// the checkpoint's bincode is not self-describing; TOML omits a None by itself.)
    pub contact_blend_angle: Option<f64>,
    /// The strain table (`[[strains]]`, docs/MODEL.md "Strains"); empty: one strain,
    /// [`strain::WILD_TYPE`], today's model. Serialised even when empty (bincode needs every
    /// field; run.json lists the table).
    pub strains: Vec<Strain>,
    /// The mutation matrix, per division and daughter (`crate::mutation`); empty: none.
    pub mutation: Vec<Vec<f64>>,
    /// Strain assignment at N0 (`[assign_strains]`, `crate::assignment`); `None`: none.
    pub assign_strains: Option<crate::assignment::Assignment>,
    /// Walls and obstacles (`[[walls]]`, [`crate::walls`], docs/MODEL.md "Walls and
    /// obstacles"); empty: none (today's model). Serialised even when empty (bincode).
    pub walls: Vec<crate::walls::Wall>,
    /// The outflow box (`[outflow]`, `crate::outflow`); `None`: no open boundary.
    pub outflow: Option<crate::outflow::Outflow>,
    /// The nutrient field (`[nutrient]`, `crate::nutrient`, docs/MODEL.md "Nutrient-limited
    /// growth"); `None`: none, every cell grows at its full rate (today's model, bit for bit).
    pub nutrient: Option<crate::nutrient::config::Nutrient>,
    /// Pressure-limited growth: p_c, each cell's growth rate × max(0, 1 − p/p_c) with p its
    /// contact pressure (docs/MODEL.md, "Pressure-limited growth"); `None`: off.
    pub growth_pressure: Option<f64>,
    /// The implicit integrator's active set (`[active_set]`, `crate::active_set`, docs/MODEL.md
    /// "Active set (sleeping cells)"); `None`: off, every cell is solved every step.
    pub active_set: Option<crate::active_set::ActiveSet>,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            aspect_ratio: 10.0,
            stiffness_ratio: 5e-7,
            max_cells: 25_000,
            max_time: 100.0,
            seed: 1,
            frame_interval: 0.05,
            checkpoint_every: 1,
            division_noise: 0.01,
            integrator: IntegratorKind::Implicit,
            initial: InitialKind::Single,
            initial_csv: None,
            defect_radius: 3.0,
            dt_max: 1e-3,
            stability_factor: 1.0,
            max_displacement: 0.01,
            skin: 0.5,
            max_overlap: 0.5,
            implicit_growth_per_step: 0.05,
            implicit_tolerance: 3e-2,
            implicit_max_iterations: 30,
            contact_blend_angle: None,
            strains: Vec::new(),
            mutation: Vec::new(),
            assign_strains: None,
            walls: Vec::new(),
            outflow: None,
            nutrient: None,
            growth_pressure: None,
            active_set: None,
        }
    }
}

/// Default `contact_blend_angle` with the implicit integrator (rad).
pub const IMPLICIT_BLEND_ANGLE: f64 = 0.02;

/// The largest aspect ratio a run accepts. Both integrators' steps scale with d0 = l0/a (the explicit one's
/// displacement bound, the implicit one's growth per step), so the cost of a run grows ∝ a: at 10³ a colony of a few
/// cells is still seconds, while an aspect ratio of 10⁷⁰ (a mistyped value, found by crates/cli/tests/hostile.rs)
/// would never finish.
pub const MAX_ASPECT_RATIO: f64 = 1000.0;

/// The most frames a run may write: max_time / frame_interval ≤ 10⁶. Each frame costs a
/// neighbour rebuild, a GSD frame and (by default) a checkpoint, so this bounds a run's
/// frames 500× above the default (2,000); it also keeps t + frame_interval > t at every
/// frame time (a relative spacing of 10⁻⁶, far above the 10⁻¹⁶ of an f64).
pub const MAX_FRAMES: f64 = 1e6;
/// The largest defect patch, in rod diameters: defect_radius ≤ 250·d0. The patch is packed
/// from the ≈ π·(2R/d0)² ≈ 8·10⁵ centres of a lattice of spacing d0/2 at this bound, which
/// holds ≈ 30,000 rods at aspect ratio 10 (R = 25 l0; more than the default max_cells) and
/// takes ~15 s (measured at 500·d0: 122,684 rods in 55 s, 2026-12, 2 loaded cores); 10⁶ l0
/// asked for 10¹⁵ candidates.
pub const MAX_DEFECT_RADIUS_D0: f64 = 250.0;
/// The smallest `implicit_growth_per_step` (d0): the step count per unit time grows as its
/// inverse; 10⁻³ is 50× below the default and 12× below the smallest value validated (0.0125).
pub const MIN_GROWTH_PER_STEP: f64 = 1e-3;
/// The smallest `implicit_tolerance`: the residual is relative to the mean contact force, and
/// below ~10⁻⁶ it nears the round-off of the force sums and of q − q_n, so Newton would run
/// out its iterations (and retries) at every step; the tests use 10⁻⁴, the validation 3·10⁻³.
pub const MIN_IMPLICIT_TOLERANCE: f64 = 1e-6;

/// Optional float fields (absent from the serialised defaults).
const OPTIONAL_FLOATS: &[&str] = &["contact_blend_angle", "growth_pressure"];

/// Documentation of one parameter.
pub struct FieldDoc {
    pub name: &'static str,
    pub unit: &'static str,
    pub help: &'static str,
}

/// Every parameter, in the order `--help` lists them.
pub const FIELDS: &[FieldDoc] = &[
    FieldDoc { name: "aspect_ratio", unit: "l0/d0", help: "cell aspect ratio a = l0/d0 at division; d0 = 1/a. Range [1, 1000] (the step scales with d0, so a run's cost grows ∝ a). Default 10" },
    FieldDoc { name: "stiffness_ratio", unit: "g·ζ/(F0·l0)", help: "growth-to-contact stiffness ratio; F0 = 1/stiffness_ratio. Range > 0. Default 5e-7 (the seed's value)" },
    FieldDoc { name: "max_cells", unit: "cells", help: "stop when the colony holds this many cells. Range ≥ 1. Default 25000" },
    FieldDoc { name: "max_time", unit: "l0/g", help: "stop at this simulated time. Range > 0. Default 100" },
    FieldDoc { name: "seed", unit: "", help: "random seed (growth rates, division angles). Default 1" },
    FieldDoc { name: "frame_interval", unit: "l0/g", help: "simulated time between trajectory frames. Range > 0 and ≥ max_time/10⁶ (at most 10⁶ frames). Default 0.05" },
    FieldDoc { name: "checkpoint_every", unit: "frames", help: "write a checkpoint every this many frames. Range ≥ 1. Default 1" },
    FieldDoc { name: "division_noise", unit: "rad", help: "each daughter's orientation is perturbed by a uniform angle in [−η, η]. Range [0, π/2]. Default 0.01" },
    FieldDoc { name: "integrator", unit: "", help: "mechanics integrator: implicit (backward Euler, Newton–CG, large steps) | explicit (forward Euler, the reference: docs/VALIDATION.md). Default implicit" },
    FieldDoc { name: "initial", unit: "", help: "initial condition: single | plus-half-defect | minus-half-defect | csv. Default single" },
    FieldDoc { name: "initial_csv", unit: "", help: "CSV of initial rods (x, y, theta, length), used with initial = csv" },
    FieldDoc { name: "defect_radius", unit: "l0", help: "radius of the disk of rods for the defect initial conditions. Range (0, 250·d0] (the disk must hold at least one rod). Default 3" },
    FieldDoc { name: "dt_max", unit: "l0/g", help: "largest explicit time step (the implicit step is set by implicit_growth_per_step). Range > 0. Default 1e-3" },
    FieldDoc { name: "stability_factor", unit: "", help: "explicit step as a fraction of the forward-Euler stability limit 2/λ_max. Range (0, 1]. Default 1" },
    FieldDoc { name: "max_displacement", unit: "d0", help: "largest displacement of any rod point per step. Range > 0. Default 0.01" },
    FieldDoc { name: "skin", unit: "d0", help: "Verlet-list skin. Range > 0. Default 0.5" },
    FieldDoc { name: "max_overlap", unit: "d0", help: "stop with an error when any overlap exceeds this. Range (0, 1]. Default 0.5" },
    FieldDoc { name: "implicit_growth_per_step", unit: "d0", help: "implicit step: the fastest-growing cell grows at most this much per step (the accuracy bound on Δt). Range [1e-3, 10]. Default 0.05" },
    FieldDoc { name: "implicit_tolerance", unit: "", help: "implicit solve: rms per-cell force residual relative to the mean contact force (no cell above 30×). Range [1e-6, 0.1]. Default 3e-2" },
    FieldDoc { name: "implicit_max_iterations", unit: "", help: "implicit solve: Newton iterations before the step is retried with half the step. Range ≥ 1. Default 30" },
    FieldDoc { name: "strains", unit: "", help: "the strain table, config file only: [[strains]] entries with the keys listed below (--help); daughters inherit their parent's strain. None: one strain, wild-type (today's model, bit for bit)" },
    FieldDoc { name: "mutation", unit: "per division", help: "the mutation matrix, config file only: mutation[i][j] (j ≠ i) is the probability that a daughter of a strain-i mother is born of strain j; one row and column per strain, diagonal 0, rows summing to ≤ 1. None: no mutation" },
    FieldDoc { name: "assign_strains", unit: "", help: "config file only: a table [assign_strains] that gives the live cells strains once the colony first holds at_cells cells (keys listed below, --help). None: founders keep their strains" },
    FieldDoc { name: "walls", unit: "l0", help: "walls and obstacles, config file only: [[walls]] entries, each kind = \"segment\" (a = [x, y], b = [x, y]; touched from both sides and at its ends) | \"line\" (point = [x, y], direction = [dx, dy]; infinite) | \"circle\" (center = [x, y], radius = r; inside = false: an obstacle the cells stay out of, true: a confinement they stay in) | \"polygon\" (points = [[x, y], ...], at least 3, closed; cells outside). Zero thickness; a rod overlaps a wall by d0/2 − (backbone distance) and feels the cell–cell Hertz force of that overlap (docs/MODEL.md). Two parallel walls closer than d0, or a wall overlapping an initial rod, are errors. None: no walls (today's model)" },
    FieldDoc { name: "outflow", unit: "l0", help: "config file only: a table [outflow] with x_min, x_max, y_min, y_max (each optional, at least one): a cell whose centre leaves the box is removed at the end of the step (an open boundary; lineage.csv records it). None: no open boundary" },
    FieldDoc { name: "nutrient", unit: "", help: "config file only: a table [nutrient] that turns on the nutrient field and nutrient-limited growth (keys listed below, --help; docs/MODEL.md \"Nutrient-limited growth\"). None: every cell grows at its full rate" },
    FieldDoc { name: "growth_pressure", unit: "F0/l0", help: "pressure-limited growth: each cell grows at g × max(0, 1 − p/p_c), p its contact pressure (Σ |contact force| / its length; docs/MODEL.md \"Pressure-limited growth\"); this value is p_c. Range > 0. None: off (cells grow whatever the pressure)" },
    FieldDoc { name: "active_set", unit: "", help: "config file only: a table [active_set] that lets the implicit integrator freeze cells at rest (sleeping cells, fixed bodies for their neighbours; keys listed below, --help; docs/MODEL.md \"Active set (sleeping cells)\"). None: off, every cell is solved every step" },
    FieldDoc { name: "contact_blend_angle", unit: "rad", help: "below this relative angle of two touching rods their closest-point contact is blended with a line contact, so the torque is continuous at parallel alignment (docs/MODEL.md); 0 = the seed's closest-point law exactly (explicit only). Range [0, 0.5]. Default 0 with integrator = explicit (the seed's law), 0.02 with implicit" },
];

/// A configuration problem, naming the field and what was expected.
#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    #[error("invalid value for `{field}`: {value} (expected {expected})")]
    Invalid { field: &'static str, value: String, expected: String },
    #[error("{0}")]
    Parse(String),
    #[error(transparent)]
    Strain(#[from] StrainError),
    #[error(transparent)]
    Wall(#[from] crate::walls::WallError),
}

impl Params {
    /// Parse a TOML table (unknown keys and wrong types are errors) and validate.
    /// Integer literals are accepted for float fields (`aspect_ratio = 5`).
    pub fn from_toml_table(mut table: toml::Table) -> Result<Params, ParamsError> {
        // the strain table is an array of tables, checked entry by entry (naming `strains[k].key`)
        let strains = table.remove("strains").map(|v| strain::from_toml(&v)).transpose()?;
        let mutation = table.remove("mutation").map(|v| crate::mutation::from_toml(&v)).transpose()?;
        let names: Vec<String> = strains.iter().flatten().map(|s| s.name.clone()).collect();
        let assign = table.remove("assign_strains").map(|v| crate::assignment::from_toml(&v, &names)).transpose()?;
        let walls = table.remove("walls").map(|v| crate::walls::from_toml(&v)).transpose()?;
        let outflow = table.remove("outflow").map(|v| crate::outflow::from_toml(&v)).transpose()?;
        let nutrient = table.remove("nutrient").map(|v| crate::nutrient::config::from_toml(&v)).transpose()?.flatten();
        let active_set = table.remove("active_set").map(|v| crate::active_set::from_toml(&v)).transpose()?;
        // check names and types first so that the error names the field
        let defaults = toml::Value::try_from(Params::default()).expect("defaults serialise");
        for (key, value) in table.iter_mut() {
            let float_field =
                matches!(defaults.get(key), Some(toml::Value::Float(_))) || OPTIONAL_FLOATS.contains(&key.as_str());
            if let (toml::Value::Integer(i), true) = (&*value, float_field) {
                *value = toml::Value::Float(*i as f64);
            }
        }
        for (key, value) in &table {
            let Some(doc) = FIELDS.iter().find(|f| f.name == key) else {
                let names: Vec<&str> = FIELDS.iter().map(|f| f.name).collect();
                return Err(ParamsError::Parse(format!(
                    "unknown field `{key}` (expected one of: {})",
                    names.join(", ")
                )));
            };
            let expected = match defaults.get(key) {
                _ if OPTIONAL_FLOATS.contains(&key.as_str()) => "a number",
                Some(toml::Value::Float(_)) => "a number",
                Some(toml::Value::Integer(_)) => "a non-negative integer",
                _ => "a string",
            };
            let ok = match (expected, value) {
                ("a number", toml::Value::Float(_)) => true,
                ("a non-negative integer", toml::Value::Integer(i)) => *i >= 0,
                ("a string", toml::Value::String(_)) => true,
                _ => false,
            };
            if !ok {
                // An integer too large for TOML's (and the flags') 64-bit signed integers
                // arrives as a float: echo it as the integer it is, not as 1.8446744073709552e19.
                if let (toml::Value::Float(v), "a non-negative integer") = (value, expected) {
                    if v.is_finite() && v.fract() == 0.0 && v.abs() >= 9.2e18 {
                        return Err(ParamsError::Invalid {
                            field: doc.name,
                            value: format!("{v:.0}"),
                            expected: "a non-negative integer ≤ 9223372036854775807".into(),
                        });
                    }
                }
                return Err(ParamsError::Invalid {
                    field: doc.name,
                    value: value.to_string(),
                    expected: expected.into(),
                });
            }
        }
        let mut p: Params = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| ParamsError::Parse(e.message().to_string()))?;
        p.strains = strains.unwrap_or_default();
        p.mutation = mutation.unwrap_or_default();
        p.assign_strains = assign;
        p.walls = walls.unwrap_or_default();
        p.outflow = outflow;
        p.nutrient = nutrient;
        p.active_set = active_set;
        p.validate()?;
        Ok(p)
    }

    /// Parse TOML text and validate.
    pub fn from_toml_str(text: &str) -> Result<Params, ParamsError> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| ParamsError::Parse(e.to_string()))?;
        Params::from_toml_table(table)
    }

    /// The blend angle in effect: `contact_blend_angle`, or by default 0 (the seed's
    /// closest-point law) for the explicit integrator and [`IMPLICIT_BLEND_ANGLE`] for the
    /// implicit one, which needs a continuous torque.
    pub fn blend_angle(&self) -> f64 {
        self.contact_blend_angle.unwrap_or(match self.integrator {
            IntegratorKind::Explicit => 0.0,
            IntegratorKind::Implicit => IMPLICIT_BLEND_ANGLE,
        })
    }

    /// The per-strain traits the engine reads (one wild-type strain without a table).
    pub fn traits(&self) -> Traits {
        Traits::of(&self.strains)
    }

    /// The strain names, indexed by strain (`wild-type` without a table).
    pub fn strain_names(&self) -> Vec<String> {
        if self.strains.is_empty() {
            vec![strain::WILD_TYPE.to_string()]
        } else {
            self.strains.iter().map(|s| s.name.clone()).collect()
        }
    }

    /// Whether the run can remove cells (a strain with a death rate, or an outflow box): its
    /// lineage.csv then has the removal columns and run.json the removal counts.
    pub fn removes_cells(&self) -> bool {
        self.outflow.is_some() || self.strains.iter().any(|s| s.death_rate > 0.0)
    }

    /// Rod diameter d0 = l0 / aspect ratio.
    pub fn diameter(&self) -> f64 {
        1.0 / self.aspect_ratio
    }

    /// Contact strength F0 = 1 / stiffness_ratio (units g = ζ = l0 = 1).
    pub fn f0(&self) -> f64 {
        1.0 / self.stiffness_ratio
    }

    /// Check every range; the first violation is reported.
    pub fn validate(&self) -> Result<(), ParamsError> {
        fn check(
            ok: bool,
            field: &'static str,
            value: impl std::fmt::Display,
            expected: impl Into<String>,
        ) -> Result<(), ParamsError> {
            if ok {
                Ok(())
            } else {
                Err(ParamsError::Invalid { field, value: value.to_string(), expected: expected.into() })
            }
        }
        let pos = |v: f64| v.is_finite() && v > 0.0;
        check(
            self.aspect_ratio.is_finite() && (1.0..=MAX_ASPECT_RATIO).contains(&self.aspect_ratio),
            "aspect_ratio",
            // 4.1e70, not its 71 digits
            if self.aspect_ratio.abs() >= 1e6 {
                format!("{:e}", self.aspect_ratio)
            } else {
                self.aspect_ratio.to_string()
            },
            format!("a number in [1, {MAX_ASPECT_RATIO}]"),
        )?;
        strain::validate(&self.strains, self.diameter())?;
        crate::mutation::validate(&self.mutation, self.strains.len(), !self.strains.is_empty())?;
        if let Some(a) = &self.assign_strains {
            crate::assignment::validate(a, self.strains.len(), self.max_cells)?;
        }
        crate::walls::validate(&self.walls, self.diameter())?;
        if let Some(o) = &self.outflow {
            crate::outflow::validate(o)?;
        }
        if let Some(n) = &self.nutrient {
            crate::nutrient::config::validate(n, self.diameter())?;
        }
        check(pos(self.stiffness_ratio), "stiffness_ratio", self.stiffness_ratio, "a finite number > 0")?;
        check(self.max_cells >= 1, "max_cells", self.max_cells, "an integer ≥ 1")?;
        check(self.max_cells <= u32::MAX as u64 / 2, "max_cells", self.max_cells, "an integer ≤ 2147483647")?;
        check(pos(self.max_time), "max_time", self.max_time, "a finite number > 0")?;
        check(pos(self.frame_interval), "frame_interval", self.frame_interval, "a finite number > 0")?;
        check(
            self.max_time / self.frame_interval <= MAX_FRAMES,
            "frame_interval",
            self.frame_interval,
            format!(
                "≥ max_time / 10⁶ = {:e}: a run writes at most 10⁶ frames (max_time = {} asks for {:.3e})",
                self.max_time / MAX_FRAMES,
                self.max_time,
                self.max_time / self.frame_interval
            ),
        )?;
        check(self.checkpoint_every >= 1, "checkpoint_every", self.checkpoint_every, "an integer ≥ 1")?;
        check(
            self.division_noise.is_finite() && (0.0..=std::f64::consts::FRAC_PI_2).contains(&self.division_noise),
            "division_noise",
            self.division_noise,
            "a number in [0, π/2]",
        )?;
        check(pos(self.defect_radius), "defect_radius", self.defect_radius, "a finite number > 0")?;
        let defect = matches!(self.initial, InitialKind::PlusHalfDefect | InitialKind::MinusHalfDefect);
        check(
            !defect || self.defect_radius * self.aspect_ratio <= MAX_DEFECT_RADIUS_D0,
            "defect_radius",
            self.defect_radius,
            format!(
                "≤ 250·d0 = {} l0 with aspect_ratio = {} (the patch is packed from ≈ π·(2R/d0)² candidate \
                 centres, at most ≈ 8·10⁵)",
                MAX_DEFECT_RADIUS_D0 / self.aspect_ratio,
                self.aspect_ratio
            ),
        )?;
        check(pos(self.dt_max), "dt_max", self.dt_max, "a finite number > 0")?;
        check(
            pos(self.stability_factor) && self.stability_factor <= 1.0,
            "stability_factor",
            self.stability_factor,
            "a number in (0, 1]",
        )?;
        check(pos(self.max_displacement), "max_displacement", self.max_displacement, "a finite number > 0")?;
        check(pos(self.skin), "skin", self.skin, "a finite number > 0")?;
        check(pos(self.max_overlap) && self.max_overlap <= 1.0, "max_overlap", self.max_overlap, "a number in (0, 1]")?;
        check(
            self.implicit_growth_per_step >= MIN_GROWTH_PER_STEP && self.implicit_growth_per_step <= 10.0,
            "implicit_growth_per_step",
            self.implicit_growth_per_step,
            "a number in [1e-3, 10] (the steps per unit time grow as 1/implicit_growth_per_step)",
        )?;
        check(
            self.implicit_tolerance >= MIN_IMPLICIT_TOLERANCE && self.implicit_tolerance <= 0.1,
            "implicit_tolerance",
            self.implicit_tolerance,
            "a number in [1e-6, 0.1] (a tighter solve is lost in round-off: every step would run \
             implicit_max_iterations and its retries)",
        )?;
        check(
            self.implicit_max_iterations >= 1,
            "implicit_max_iterations",
            self.implicit_max_iterations,
            "an integer ≥ 1",
        )?;
        if let Some(a) = &self.active_set {
            crate::active_set::validate(a)?;
            check(
                self.integrator == IntegratorKind::Implicit,
                "active_set",
                "(a table)",
                "integrator = implicit (the explicit reference moves every cell every step)",
            )?;
        }
        if let Some(pc) = self.growth_pressure {
            check(pc.is_finite() && pc > 0.0, "growth_pressure", pc, "a finite number > 0")?;
        }
        let blend = self.blend_angle();
        check(blend.is_finite() && (0.0..=0.5).contains(&blend), "contact_blend_angle", blend, "a number in [0, 0.5]")?;
        check(
            self.integrator == IntegratorKind::Explicit || blend > 0.0,
            "contact_blend_angle",
            blend,
            "> 0 with integrator = implicit (the closest-point torque flips sign at parallel alignment, where Newton's method cannot converge)",
        )?;
        match (self.initial, &self.initial_csv) {
            (InitialKind::Csv, None) => {
                return Err(ParamsError::Invalid {
                    field: "initial_csv",
                    value: "(none)".into(),
                    expected: "a CSV path when initial = csv".into(),
                })
            }
            (k, Some(p)) if k != InitialKind::Csv => {
                return Err(ParamsError::Invalid {
                    field: "initial",
                    value: format!("{k:?} with initial_csv = {}", p.display()),
                    expected: "csv when initial_csv is given".into(),
                })
            }
            _ => {}
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {

    /// Every numeric "Default X" in the field help is the value `Params::default()` has
    /// (regression: max_overlap's help said 1 while the default was 0.5).
    #[test]
    fn help_defaults_match_the_defaults() {
        let table: toml::Table = toml::from_str(&toml::to_string(&Params::default()).unwrap()).unwrap();
        let mut checked = 0;
        for f in FIELDS {
            let Some(rest) = f.help.split("Default ").nth(1) else { continue };
            let word = rest.split([' ', ',', ';', ')']).next().unwrap();
            let Ok(said) = word.parse::<f64>() else { continue };
            let value = match table.get(f.name) {
                Some(toml::Value::Float(x)) => *x,
                Some(toml::Value::Integer(k)) => *k as f64,
                // unset: a default that depends on another field (contact_blend_angle)
                None => continue,
                other => panic!("{}: help says Default {word}, default is {other:?}", f.name),
            };
            assert_eq!(said, value, "{}: help says Default {word}", f.name);
            checked += 1;
        }
        assert!(checked >= 10, "{checked}");
    }
    use super::*;

    #[test]
    fn defaults_are_valid_and_documented() {
        Params::default().validate().unwrap();
        let t = toml::Value::try_from(Params { initial_csv: None, ..Params::default() }).unwrap();
        let keys: Vec<_> = t.as_table().unwrap().keys().cloned().collect();
        for k in &keys {
            assert!(FIELDS.iter().any(|f| f.name == k), "{k} undocumented");
        }
        // initial_csv, contact_blend_angle, assign_strains, outflow, nutrient, growth_pressure and
        // active_set (None) are not serialised, every other field is
        assert_eq!(keys.len() + 7, FIELDS.len());
    }

    #[test]
    fn huge_integers_are_echoed_as_integers() {
        let mut t = toml::Table::new();
        t.insert("seed".into(), toml::Value::Float(18446744073709551615u64 as f64));
        let e = Params::from_toml_table(t).unwrap_err().to_string();
        assert!(e.contains("`seed`: 18446744073709551616 ") && !e.contains("e19"), "{e}");
    }

    #[test]
    fn unknown_key_and_wrong_type_are_errors() {
        let e = Params::from_toml_str("aspect_ratoi = 3.0").unwrap_err().to_string();
        assert!(e.contains("aspect_ratoi"), "{e}");
        let e = Params::from_toml_str("aspect_ratio = \"big\"").unwrap_err().to_string();
        assert!(e.contains("aspect_ratio") && e.contains("expected a number"), "{e}");
    }

    #[test]
    fn integer_literals_widen_to_float_fields_only() {
        let p = Params::from_toml_str("aspect_ratio = 5\nmax_cells = 7").unwrap();
        assert_eq!((p.aspect_ratio, p.max_cells), (5.0, 7));
        let e = Params::from_toml_str("max_cells = 7.5").unwrap_err().to_string();
        assert!(e.contains("max_cells"), "{e}");
    }

    #[test]
    fn ranges_are_enforced() {
        for (text, field) in [
            ("aspect_ratio = 0.5", "aspect_ratio"),
            ("aspect_ratio = nan", "aspect_ratio"),
            // a regression: a value that validates as a number but makes a run that never ends
            ("aspect_ratio = 4.1e70", "aspect_ratio"),
            ("aspect_ratio = 1000.5", "aspect_ratio"),
            ("stiffness_ratio = 0.0", "stiffness_ratio"),
            ("stiffness_ratio = -1e-7", "stiffness_ratio"),
            ("max_cells = 0", "max_cells"),
            ("frame_interval = -1.0", "frame_interval"),
            ("division_noise = 3.0", "division_noise"),
            ("initial = \"csv\"", "initial_csv"),
        ] {
            let e = Params::from_toml_str(text).unwrap_err().to_string();
            assert!(e.contains(field), "{text}: {e}");
        }
        let e = Params::from_toml_str("max_cells = -3").unwrap_err().to_string();
        assert!(e.contains("max_cells"), "{e}");
    }

    /// Values that would make a run unbounded are refused up front, naming the field
    /// (issue 17): frames without time advancing, steps that never end, a patch of ~10¹³ rods.
    #[test]
    fn values_that_run_away_are_refused() {
        for (text, field, needle) in [
            ("frame_interval = 1e-300", "frame_interval", "at most 10⁶ frames"),
            ("frame_interval = 1e-5", "frame_interval", "max_time / 10⁶ = 1e-4"),
            ("max_time = 1e9", "frame_interval", "at most 10⁶ frames"),
            ("max_time = 1e308\nframe_interval = 1e-10", "frame_interval", "10⁶ frames"),
            ("implicit_growth_per_step = 1e-300", "implicit_growth_per_step", "[1e-3, 10]"),
            ("implicit_growth_per_step = 9e-4", "implicit_growth_per_step", "[1e-3, 10]"),
            ("implicit_tolerance = 1e-300", "implicit_tolerance", "[1e-6, 0.1]"),
            ("implicit_tolerance = 5e-7", "implicit_tolerance", "[1e-6, 0.1]"),
            ("initial = \"plus-half-defect\"\ndefect_radius = 1e6", "defect_radius", "250·d0 = 25 l0"),
            ("initial = \"minus-half-defect\"\ndefect_radius = 25.001", "defect_radius", "250·d0"),
            ("initial = \"plus-half-defect\"\naspect_ratio = 2\ndefect_radius = 126", "defect_radius", "= 125 l0"),
        ] {
            let e = Params::from_toml_str(text).unwrap_err().to_string();
            assert!(e.contains(&format!("`{field}`")) && e.contains(needle), "{text}: {e}");
        }
        // the bounds themselves are accepted, and defect_radius only matters for a patch
        for text in [
            "frame_interval = 1e-4",
            "max_time = 1e5\nframe_interval = 0.1",
            "implicit_growth_per_step = 1e-3",
            "implicit_tolerance = 1e-6",
            "initial = \"plus-half-defect\"\ndefect_radius = 25",
            "defect_radius = 1e6",
        ] {
            Params::from_toml_str(text).unwrap_or_else(|e| panic!("{text}: {e}"));
        }
    }

    /// A strain table in a config: parsed with defaults for missing traits, checked against
    /// this run's d0, errors naming `strains[k].key`; it survives JSON (run.json) and bincode
    /// (the checkpoint) unchanged.
    #[test]
    fn a_strain_table_parses_validates_and_round_trips() {
        let text = "aspect_ratio = 4\n[[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"\ngrowth_factor = 1.5";
        let p = Params::from_toml_str(text).unwrap();
        assert_eq!(p.strain_names(), vec!["A", "B"]);
        assert_eq!(p.traits().growth_factor, vec![1.0, 1.5]);
        let json = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<Params>(&json).unwrap(), p);
        assert_eq!(bincode::deserialize::<Params>(&bincode::serialize(&p).unwrap()).unwrap(), p);
        // no table: one strain, the wild type; run.json from before strains (no key) still reads
        assert_eq!(Params::default().strain_names(), vec![strain::WILD_TYPE]);
        let mut old: serde_json::Value = serde_json::to_value(Params::default()).unwrap();
        old.as_object_mut().unwrap().remove("strains");
        assert_eq!(serde_json::from_value::<Params>(old).unwrap(), Params::default());
        // d0 is this run's: 0.2 l0 at aspect ratio 5
        let e = Params::from_toml_str("aspect_ratio = 5\n[[strains]]\nname = \"A\"\ndivision_length = 0.15")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`strains[0].division_length`: 0.15") && e.contains("[0.2, 10]"), "{e}");
        let p = Params::from_toml_str("[[strains]]\nname = \"A\"\ndeath_rate = 0.5").unwrap();
        assert_eq!((p.traits().death_rate, p.removes_cells()), (vec![0.5], true));
        let e = Params::from_toml_str("[[strains]]\nname = \"A\"\ndeath_rate = -0.5").unwrap_err().to_string();
        assert!(e.contains("`strains[0].death_rate`: -0.5") && e.contains("≥ 0"), "{e}");
        assert!(!Params::default().removes_cells());
        let e = Params::from_toml_str("strains = []").unwrap_err().to_string();
        assert!(e.contains("`strains`"), "{e}");
    }

    /// `[outflow]` parses, validates (errors naming `outflow.key`) and survives JSON and bincode.
    #[test]
    fn an_outflow_box_parses_validates_and_round_trips() {
        let p = Params::from_toml_str("[outflow]\nx_min = -3\nx_max = 3").unwrap();
        let o = p.outflow.unwrap();
        assert_eq!((o.x_min, o.x_max, o.y_min), (Some(-3.0), Some(3.0), None));
        assert!(p.removes_cells());
        let json = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<Params>(&json).unwrap(), p);
        assert_eq!(bincode::deserialize::<Params>(&bincode::serialize(&p).unwrap()).unwrap(), p);
        let e = Params::from_toml_str("[outflow]\nx_min = 3\nx_max = -3").unwrap_err().to_string();
        assert!(e.contains("`outflow.x_max`: -3"), "{e}");
        // a run.json from before outflow existed (no key) still reads
        let mut old: serde_json::Value = serde_json::to_value(Params::default()).unwrap();
        old.as_object_mut().unwrap().remove("outflow");
        assert_eq!(serde_json::from_value::<Params>(old).unwrap(), Params::default());
    }

    #[test]
    fn blend_angle_defaults_by_integrator_and_is_validated() {
        assert_eq!(Params::default().integrator, IntegratorKind::Implicit);
        assert_eq!(Params::default().blend_angle(), IMPLICIT_BLEND_ANGLE);
        let p = Params::from_toml_str("integrator = \"explicit\"").unwrap();
        assert_eq!(p.blend_angle(), 0.0);
        let p = Params::from_toml_str("contact_blend_angle = 0.05").unwrap();
        assert_eq!(p.blend_angle(), 0.05);
        let p = Params::from_toml_str("integrator = \"explicit\"\ncontact_blend_angle = 0").unwrap();
        assert_eq!(p.blend_angle(), 0.0);
        let e = Params::from_toml_str("contact_blend_angle = 0.0").unwrap_err().to_string();
        assert!(e.contains("contact_blend_angle") && e.contains("implicit"), "{e}");
        let e = Params::from_toml_str("contact_blend_angle = \"x\"").unwrap_err().to_string();
        assert!(e.contains("contact_blend_angle") && e.contains("a number"), "{e}");
        let e = Params::from_toml_str("contact_blend_angle = 0.7").unwrap_err().to_string();
        assert!(e.contains("[0, 0.5]"), "{e}");
    }
}
