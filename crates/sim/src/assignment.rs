//! Strain assignment at N0: once, when the colony first holds `at_cells` cells, the live cells
//! are given strains — at random with given fractions, in angular sectors, or one mutant at the
//! rim, the centre or a random cell (docs/MODEL.md, "Assigning strains at N0"). Before that every
//! cell is of the first strain; the colony grown from one founder is the same until then.

use crate::colony::State;
use crate::growth::strain_growth_rate;
use crate::rng::{random_u64, uniform, Purpose};
use crate::strain::{StrainError, Traits};
use serde::{Deserialize, Serialize};

/// How the live cells get their strains at N0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AssignMode {
    /// Each cell independently: strain k with probability `fractions[k]`.
    Fractions,
    /// By the angle of its centre about the colony's centroid: strain k in a sector of
    /// 2π·`fractions[k]`, the sectors in table order counter-clockwise from the +x axis.
    Sectors,
    /// One cell becomes `mutant`; every other keeps its strain (the first, from one founder).
    Mutant,
}

/// Where the single mutant is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MutantPlace {
    /// The cell whose centre is farthest from the centroid.
    Rim,
    /// The cell whose centre is nearest the centroid.
    Centre,
    /// A cell drawn uniformly (the smallest hash of (seed, id, assignment)).
    Random,
}

/// The `[assign_strains]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Assignment {
    /// N0: assign when the colony first holds at least this many cells.
    pub at_cells: u64,
    pub mode: AssignMode,
    /// One per strain, summing to 1 (modes fractions and sectors).
    pub fractions: Vec<f64>,
    /// The mutant's strain index (mode mutant).
    pub mutant: u32,
    pub place: MutantPlace,
}

/// The keys of `[assign_strains]`, for `--help`.
pub const ASSIGN_FIELDS: &[(&str, &str)] = &[
    ("at_cells", "N0: assign once the colony first holds this many cells. Range [1, max_cells]. Default 100 (the study's alleles)"),
    ("mode", "fractions (each cell at random) | sectors (angular sectors about the centroid) | mutant (one cell). Required"),
    ("fractions", "one number per strain, ≥ 0, summing to 1: the probabilities (fractions) or sector widths / 2π (sectors)"),
    ("mutant", "mode mutant: the mutant's strain (a name); every other cell keeps its strain (the first, from one founder)"),
    ("place", "mode mutant: rim (farthest from the centroid) | centre (nearest) | random. Default random"),
];

fn invalid(field: impl Into<String>, value: impl std::fmt::Display, expected: impl Into<String>) -> StrainError {
    StrainError::Invalid { field: field.into(), value: value.to_string(), expected: expected.into() }
}

/// Parse `[assign_strains]` against the strain names (`names` empty: no strain table), naming
/// `assign_strains.key` in errors.
pub fn from_toml(value: &toml::Value, names: &[String]) -> Result<Assignment, StrainError> {
    let toml::Value::Table(t) = value else { return Err(invalid("assign_strains", value, "a table")) };
    if names.len() < 2 {
        return Err(invalid("assign_strains", "(a table)", "a strain table of at least two strains ([[strains]])"));
    }
    let field = |k: &str| format!("assign_strains.{k}");
    let text = |k: &str| -> Result<Option<String>, StrainError> {
        match t.get(k) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(v) => Err(invalid(field(k), v, "a string")),
        }
    };
    if let Some(k) = t.keys().find(|k| !ASSIGN_FIELDS.iter().any(|f| f.0 == k.as_str())) {
        let keys: Vec<&str> = ASSIGN_FIELDS.iter().map(|f| f.0).collect();
        return Err(invalid(field(k), "(unknown key)", format!("one of: {}", keys.join(", "))));
    }
    let at_cells = match t.get("at_cells") {
        None => 100,
        Some(toml::Value::Integer(n)) if *n >= 1 => *n as u64,
        Some(v) => return Err(invalid(field("at_cells"), v, "an integer ≥ 1")),
    };
    let mode = match text("mode")?.as_deref() {
        Some("fractions") => AssignMode::Fractions,
        Some("sectors") => AssignMode::Sectors,
        Some("mutant") => AssignMode::Mutant,
        Some(other) => return Err(invalid(field("mode"), other, "fractions, sectors or mutant")),
        None => return Err(invalid(field("mode"), "(none)", "fractions, sectors or mutant")),
    };
    let fractions = match t.get("fractions") {
        None => Vec::new(),
        Some(toml::Value::Array(a)) => a
            .iter()
            .map(|v| match v {
                toml::Value::Float(x) => Ok(*x),
                toml::Value::Integer(i) => Ok(*i as f64),
                _ => Err(invalid(field("fractions"), v, "numbers")),
            })
            .collect::<Result<_, _>>()?,
        Some(v) => return Err(invalid(field("fractions"), v, "an array of numbers, one per strain")),
    };
    let mutant = match text("mutant")? {
        None => None,
        Some(n) => Some(names.iter().position(|s| *s == n).ok_or_else(|| {
            invalid(field("mutant"), format!("{n:?}"), format!("a strain's name ({})", names.join(", ")))
        })? as u32),
    };
    let place = match text("place")?.as_deref() {
        None | Some("random") => MutantPlace::Random,
        Some("rim") => MutantPlace::Rim,
        Some("centre") | Some("center") => MutantPlace::Centre,
        Some(other) => return Err(invalid(field("place"), other, "rim, centre or random")),
    };
    if mode == AssignMode::Mutant && mutant.is_none() {
        return Err(invalid(field("mutant"), "(none)", "the mutant's strain name with mode = mutant"));
    }
    Ok(Assignment { at_cells, mode, fractions, mutant: mutant.unwrap_or(0), place })
}

/// Check an assignment against the number of strains and `max_cells`; the first violation is
/// reported.
pub fn validate(a: &Assignment, strains: usize, max_cells: u64) -> Result<(), StrainError> {
    let field = |k: &str| format!("assign_strains.{k}");
    if strains < 2 {
        return Err(invalid("assign_strains", "(a table)", "a strain table of at least two strains ([[strains]])"));
    }
    if a.at_cells < 1 || a.at_cells > max_cells {
        return Err(invalid(field("at_cells"), a.at_cells, format!("an integer in [1, max_cells = {max_cells}]")));
    }
    match a.mode {
        AssignMode::Fractions | AssignMode::Sectors => {
            if a.fractions.len() != strains {
                return Err(invalid(
                    field("fractions"),
                    format!("{} numbers", a.fractions.len()),
                    format!("{strains} numbers, one per strain"),
                ));
            }
            if let Some(f) = a.fractions.iter().find(|f| !(f.is_finite() && **f >= 0.0)) {
                return Err(invalid(field("fractions"), f, "numbers ≥ 0"));
            }
            let sum: f64 = a.fractions.iter().sum();
            if (sum - 1.0).abs() > 1e-9 {
                return Err(invalid(field("fractions"), format!("a sum of {sum}"), "a sum of 1"));
            }
        }
        AssignMode::Mutant if a.mutant as usize >= strains => {
            return Err(invalid(field("mutant"), a.mutant, format!("a strain index below {strains}")));
        }
        AssignMode::Mutant => {}
    }
    Ok(())
}

/// Assign the strains by `a` if the colony has reached N0 and they were not assigned before;
/// returns whether it assigned. Each assigned cell takes its new strain's growth rate (f × its
/// own draw, `traits`) and division length from then on; its lineage row records the assigned
/// strain. (The run's parameters are passed in pieces: `params` owns this module's types.)
pub fn assign_once(state: &mut State, a: &Assignment, traits: &Traits, seed: u64) -> bool {
    if state.strains_assigned_at.is_some() || (state.colony.len() as u64) < a.at_cells {
        return false;
    }
    let c = &state.colony;
    let n = c.len();
    let (cx, cy) = (c.x.iter().sum::<f64>() / n as f64, c.y.iter().sum::<f64>() / n as f64);
    let by_fraction = |u: f64| -> u32 {
        let mut cumulative = 0.0;
        for (k, f) in a.fractions.iter().enumerate() {
            cumulative += f;
            if u < cumulative {
                return k as u32;
            }
        }
        // u within round-off of 1 past a sum of 1: the last strain with a nonzero fraction
        a.fractions.iter().rposition(|&f| f > 0.0).unwrap_or(0) as u32
    };
    let strains: Vec<u32> = match a.mode {
        AssignMode::Fractions => {
            c.id.iter().map(|&id| by_fraction(uniform(seed, id, Purpose::Assignment, 0))).collect()
        }
        AssignMode::Sectors => (0..n)
            .map(|i| {
                by_fraction((c.y[i] - cy).atan2(c.x[i] - cx).rem_euclid(std::f64::consts::TAU) / std::f64::consts::TAU)
            })
            .collect(),
        AssignMode::Mutant => {
            let r2 = |i: usize| (c.x[i] - cx).powi(2) + (c.y[i] - cy).powi(2);
            // ties broken by the lower id, so the choice is a function of the state alone
            let key = |i: usize| match a.place {
                MutantPlace::Rim => (-r2(i), c.id[i]),
                MutantPlace::Centre => (r2(i), c.id[i]),
                MutantPlace::Random => (random_u64(seed, c.id[i], Purpose::Assignment, 1) as f64, c.id[i]),
            };
            let chosen = (0..n).min_by(|&i, &j| key(i).partial_cmp(&key(j)).expect("finite")).expect("cells");
            (0..n).map(|i| if i == chosen { a.mutant } else { c.strain[i] }).collect()
        }
    };
    for (i, s) in strains.into_iter().enumerate() {
        let id = state.colony.id[i];
        let g = strain_growth_rate(seed, id, traits.growth_factor[s as usize]);
        state.colony.strain[i] = s;
        state.colony.growth_rate[i] = g;
        let r = &mut state.lineage.records[id as usize];
        r.strain = s;
        r.growth_rate = g;
    }
    state.strains_assigned_at = Some(state.time);
    true
}
