//! From the flags to the list of runs, each with validated parameters: every
//! value goes through `Params::from_toml_table`, so a bad value is reported with
//! the flag that gave it and the parameter it names, before anything runs.

use super::record::{RunKey, Side};
use crate::UsageError;
use colony_sim::params::Params;

/// Parameters this command sets itself; `--set` may not touch them.
const OWNED: &[(&str, &str)] = &[
    ("aspect_ratio", "--aspects"),
    ("seed", "--seeds"),
    ("max_cells", "--cells"),
    ("integrator", "the command (both are run)"),
    ("implicit_growth_per_step", "--gps"),
];

/// What the flags ask for. Serialised into DIR/config.json: a rerun into the
/// same DIR must ask for the same colonies (aspects, seeds and gps may grow).
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub cells: u64,
    pub allele_cells: u64,
    pub set: Vec<String>,
    pub implicit_set: Vec<String>,
    pub explicit_set: Vec<String>,
    /// the reference column: the explicit runs, or (`--reference implicit`, no explicit runs)
    /// the implicit column with the smallest gps
    pub reference: Side,
    /// `--checkpoint-every`: simulated time between a run's checkpoints (None: none). Part of
    /// what defines the colonies, since the neighbour list is rebuilt at each checkpoint.
    pub checkpoint_every: Option<f64>,
}

impl Config {
    pub fn to_json(&self) -> serde_json::Value {
        let mut v = serde_json::json!({
            "cells": self.cells,
            "allele_cells": self.allele_cells,
            "set": self.set,
            "implicit_set": self.implicit_set,
            "explicit_set": self.explicit_set,
        });
        // recorded only when not the default, so directories made before the flag existed still match
        if self.reference == Side::Implicit {
            v["reference"] = "implicit".into();
        }
        if let Some(t) = self.checkpoint_every {
            v["checkpoint_every"] = t.into();
        }
        v
    }
}

/// The runs to do, with their parameters.
pub struct Plan {
    pub config: Config,
    pub aspects: Vec<f64>,
    pub seeds: u64,
    pub gps: Vec<f64>,
    pub runs: Vec<(RunKey, Params)>,
}

/// A column of the table: the integrator and its step bound (gps; none for explicit).
pub type Column = (Side, Option<f64>);

impl Plan {
    /// The reference column and the compared columns, in table order.
    pub fn columns(&self) -> (Column, Vec<Column>) {
        match self.config.reference {
            Side::Explicit => ((Side::Explicit, None), self.gps.iter().map(|&g| (Side::Implicit, Some(g))).collect()),
            Side::Implicit => {
                let finest = self.gps.iter().copied().fold(f64::INFINITY, f64::min);
                let rest = self.gps.iter().filter(|&&g| g != finest).map(|&g| (Side::Implicit, Some(g))).collect();
                ((Side::Implicit, Some(finest)), rest)
            }
        }
    }
}

/// A flag value as a TOML scalar (number, boolean, quoted string), else the bare text as a string
/// (so `--set integrator=implicit` and `--set initial=single` need no quotes).
pub fn toml_scalar(text: &str) -> toml::Value {
    match format!("v = {text}").parse::<toml::Table>() {
        Ok(mut t) if t.len() == 1 => t.remove("v").expect("one key"),
        _ => toml::Value::String(text.to_string()),
    }
}

/// `key=value` pairs of one flag into `table`.
fn apply_sets(table: &mut toml::Table, flag: &str, sets: &[String]) -> Result<(), UsageError> {
    for s in sets {
        let Some((k, v)) = s.split_once('=') else {
            return Err(UsageError(format!("{flag} `{s}`: expected key=value")));
        };
        let k = k.trim();
        if let Some((_, owner)) = OWNED.iter().find(|(name, _)| *name == k) {
            return Err(UsageError(format!("{flag} {k}: `{k}` is set by {owner}")));
        }
        table.insert(k.to_string(), toml_scalar(v.trim()));
    }
    Ok(())
}

fn params(table: &toml::Table, what: &str) -> Result<Params, UsageError> {
    Params::from_toml_table(table.clone()).map_err(|e| UsageError(format!("{what}: {e}")))
}

/// A comma list of numbers, each checked as parameter `field` (so the range comes from Params).
fn numbers(flag: &str, text: &str, field: &str, base: &toml::Table) -> Result<Vec<f64>, UsageError> {
    let mut out: Vec<f64> = Vec::new();
    for t in text.split(',').map(str::trim) {
        let v: f64 = t.parse().map_err(|_| UsageError(format!("{flag}: `{t}` is not a number")))?;
        let mut table = base.clone();
        table.insert(field.into(), toml::Value::Float(v));
        params(&table, &format!("{flag} {t}"))?;
        if out.contains(&v) {
            return Err(UsageError(format!("{flag}: {t} is given twice")));
        }
        out.push(v);
    }
    Ok(out)
}

pub struct Flags<'a> {
    pub cells: u64,
    pub seeds: u64,
    pub aspects: &'a str,
    pub gps: &'a str,
    pub allele_cells: Option<u64>,
    pub set: Vec<String>,
    pub implicit_set: Vec<String>,
    pub explicit_set: Vec<String>,
    pub reference: Side,
    pub checkpoint_every: Option<f64>,
}

/// Default allele assignment: the seed's N = 100, or N/2 in colonies smaller than
/// 200 cells, so that the alleles have half the growth to mix.
pub fn default_allele_cells(cells: u64) -> u64 {
    (cells / 2).clamp(1, 100)
}

impl Plan {
    pub fn new(f: Flags) -> Result<Plan, UsageError> {
        let mut common = toml::Table::new();
        apply_sets(&mut common, "--set", &f.set)?;
        params(&common, "--set")?;
        let mut sides = Vec::new();
        for (side, flag, sets) in
            [(Side::Explicit, "--explicit-set", &f.explicit_set), (Side::Implicit, "--implicit-set", &f.implicit_set)]
        {
            let mut t = common.clone();
            apply_sets(&mut t, flag, sets)?;
            t.insert("integrator".into(), toml::Value::String(side.name().into()));
            // a value valid for one integrator only is reported against the flag that gave it
            let what = if sets.is_empty() {
                format!("--set (with integrator = {})", side.name())
            } else {
                format!("--set/{flag}")
            };
            params(&t, &what)?;
            sides.push((side, t));
        }
        let mut sized = common.clone();
        sized.insert("max_cells".into(), toml::Value::Integer(i64::try_from(f.cells).unwrap_or(i64::MAX)));
        params(&sized, &format!("--cells {}", f.cells))?;
        if f.seeds == 0 {
            return Err(UsageError("invalid value for `--seeds`: 0 (expected an integer ≥ 1)".into()));
        }
        let aspects = numbers("--aspects", f.aspects, "aspect_ratio", &common)?;
        let gps = numbers("--gps", f.gps, "implicit_growth_per_step", &sides[1].1)?;
        if f.reference == Side::Implicit && gps.len() < 2 {
            return Err(UsageError(
                "--reference implicit: give at least two --gps values (the smallest is the reference)".into(),
            ));
        }
        let allele_cells = f.allele_cells.unwrap_or_else(|| default_allele_cells(f.cells));
        if !(1..=f.cells).contains(&allele_cells) {
            return Err(UsageError(format!(
                "invalid value for `--allele-cells`: {allele_cells} (expected an integer in [1, --cells = {}])",
                f.cells
            )));
        }
        if let Some(t) = f.checkpoint_every {
            if !(t.is_finite() && t > 0.0) {
                return Err(UsageError(format!(
                    "invalid value for `--checkpoint-every`: {t} (expected a simulated time > 0, in l0/g)"
                )));
            }
        }
        let mut runs = Vec::new();
        for &aspect in &aspects {
            for seed in 1..=f.seeds {
                for (side, table) in
                    sides.iter().filter(|(side, _)| *side == Side::Implicit || f.reference == Side::Explicit)
                {
                    let variants: Vec<Option<f64>> =
                        if *side == Side::Implicit { gps.iter().map(|&g| Some(g)).collect() } else { vec![None] };
                    for g in variants {
                        let key = RunKey { aspect, seed, side: *side, gps: g };
                        let mut t = table.clone();
                        t.insert("aspect_ratio".into(), toml::Value::Float(aspect));
                        t.insert("seed".into(), toml::Value::Integer(seed as i64));
                        t.insert("max_cells".into(), sized["max_cells"].clone());
                        if let Some(g) = g {
                            t.insert("implicit_growth_per_step".into(), toml::Value::Float(g));
                        }
                        runs.push((key, params(&t, &key.to_string())?));
                    }
                }
            }
        }
        let config = Config {
            cells: f.cells,
            allele_cells,
            set: f.set,
            implicit_set: f.implicit_set,
            explicit_set: f.explicit_set,
            reference: f.reference,
            checkpoint_every: f.checkpoint_every,
        };
        Ok(Plan { config, aspects, seeds: f.seeds, gps, runs })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flags<'a>(aspects: &'a str, gps: &'a str) -> Flags<'a> {
        Flags {
            cells: 40,
            seeds: 2,
            aspects,
            gps,
            allele_cells: None,
            set: vec![],
            implicit_set: vec![],
            explicit_set: vec![],
            reference: Side::Explicit,
            checkpoint_every: None,
        }
    }

    #[test]
    fn runs_cover_aspects_seeds_and_one_implicit_column_per_gps() {
        let mut f = flags("2,5", "0.2,0.1");
        f.set = vec!["division_noise=0.02".into()];
        f.implicit_set = vec!["implicit_tolerance=1e-4".into()];
        let p = Plan::new(f).unwrap();
        // 2 aspects × 2 seeds × (1 explicit + 2 implicit)
        assert_eq!(p.runs.len(), 12);
        assert_eq!(p.config.allele_cells, 20);
        for (k, params) in &p.runs {
            assert_eq!((params.aspect_ratio, params.seed, params.max_cells), (k.aspect, k.seed, 40));
            assert_eq!(params.division_noise, 0.02);
            match k.side {
                Side::Explicit => assert!(
                    params.integrator == colony_sim::params::IntegratorKind::Explicit
                        && params.implicit_tolerance == colony_sim::Params::default().implicit_tolerance
                ),
                Side::Implicit => {
                    assert!(params.implicit_growth_per_step == k.gps.unwrap() && params.implicit_tolerance == 1e-4)
                }
            }
        }
    }

    #[test]
    fn an_implicit_reference_runs_no_explicit_colonies_and_compares_against_the_smallest_gps() {
        let p = Plan::new(Flags { reference: Side::Implicit, ..flags("5", "0.1,0.025,0.05") }).unwrap();
        // 1 aspect × 2 seeds × 3 implicit
        assert_eq!(p.runs.len(), 6);
        assert!(p.runs.iter().all(|(k, _)| k.side == Side::Implicit));
        let (reference, rest) = p.columns();
        assert_eq!(reference, (Side::Implicit, Some(0.025)));
        assert_eq!(rest, vec![(Side::Implicit, Some(0.1)), (Side::Implicit, Some(0.05))]);
        assert_eq!(p.config.to_json()["reference"], "implicit");
        // the default leaves config.json as before the flag existed
        let d = Plan::new(flags("5", "0.1")).unwrap();
        assert!(d.config.to_json().get("reference").is_none());
        assert_eq!(d.columns(), ((Side::Explicit, None), vec![(Side::Implicit, Some(0.1))]));
        let e = Plan::new(Flags { reference: Side::Implicit, ..flags("5", "0.1") }).err().unwrap().0;
        assert!(e.contains("--reference implicit") && e.contains("--gps"), "{e}");
    }

    #[test]
    fn bad_values_name_the_flag_and_the_field() {
        let err = |f: Flags| Plan::new(f).err().unwrap().0;
        let e = err(flags("0.5", "0.1"));
        assert!(e.contains("--aspects 0.5") && e.contains("aspect_ratio"), "{e}");
        let e = err(Flags { cells: 0, ..flags("5", "0.1") });
        assert!(e.contains("--cells 0") && e.contains("max_cells"), "{e}");
        let e = err(flags("5", "0"));
        assert!(e.contains("--gps 0") && e.contains("implicit_growth_per_step"), "{e}");
        assert!(err(flags("5,x", "0.1")).contains("`x` is not a number"));
        assert!(err(flags("5,5", "0.1")).contains("twice"));
        let e = err(Flags { set: vec!["stiffness_ratio=-1".into()], ..flags("5", "0.1") });
        assert!(e.contains("--set") && e.contains("stiffness_ratio"), "{e}");
        let e = err(Flags { implicit_set: vec!["implicit_tolerance".into()], ..flags("5", "0.1") });
        assert!(e.contains("--implicit-set") && e.contains("key=value"), "{e}");
        let e = err(Flags { set: vec!["aspect_ratio=3".into()], ..flags("5", "0.1") });
        assert!(e.contains("--aspects"), "{e}");
        let e = err(Flags { explicit_set: vec!["no_such=1".into()], ..flags("5", "0.1") });
        assert!(e.contains("--explicit-set") && e.contains("no_such"), "{e}");
        let e = err(Flags { allele_cells: Some(41), ..flags("5", "0.1") });
        assert!(e.contains("--allele-cells"), "{e}");
        assert!(err(Flags { seeds: 0, ..flags("5", "0.1") }).contains("--seeds"));
        for bad in [0.0, -1.0, f64::NAN] {
            assert!(err(Flags { checkpoint_every: Some(bad), ..flags("5", "0.1") }).contains("--checkpoint-every"));
        }
    }

    #[test]
    fn flag_values_are_toml_scalars() {
        assert_eq!(toml_scalar("3"), toml::Value::Integer(3));
        assert_eq!(toml_scalar("1e-3"), toml::Value::Float(1e-3));
        assert_eq!(toml_scalar("true"), toml::Value::Boolean(true));
        assert_eq!(toml_scalar("\"a b\""), toml::Value::String("a b".into()));
        assert_eq!(toml_scalar("implicit"), toml::Value::String("implicit".into()));
        assert_eq!(default_allele_cells(40), 20);
        assert_eq!(default_allele_cells(5000), 100);
        assert_eq!(default_allele_cells(1), 1);
    }
}
