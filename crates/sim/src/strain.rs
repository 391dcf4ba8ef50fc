//! Strains: heritable traits carried by every cell (docs/MODEL.md, "Strains").
//!
//! A run's parameters hold a table of strains (`[[strains]]` in the config); every cell
//! carries the index of its strain in that table, and daughters inherit it. No table is one
//! strain, [`WILD_TYPE`], whose traits are today's model exactly: growth factor 1 (the drawn
//! growth rate unchanged, bit for bit) and division length l0.

use serde::{Deserialize, Serialize};

/// The name of the one strain of a run without a strain table.
pub const WILD_TYPE: &str = "wild-type";
/// The longest division length a strain may have (l0): the neighbour grid's bins are sized by
/// the longest rod, so one very long strain coarsens the grid for every cell; 10 l0 is an
/// aspect ratio 10× the run's, beyond the shape mixtures the model is meant for.
pub const MAX_DIVISION_LENGTH: f64 = 10.0;
/// The longest strain name (bytes): names are GSD type names, shown in plots and legends.
pub const MAX_NAME_BYTES: usize = 63;

/// One strain's heritable traits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Strain {
    /// Unique name: letters, digits, `-`, `_`, `.`, not all digits (so that a CSV cell that is
    /// a number is always an index).
    pub name: String,
    /// f: a cell's growth rate is f × its draw from U[g/2, 3g/2] (the same random number).
    #[serde(default = "one")]
    pub growth_factor: f64,
    /// The length at which the strain's cells divide (l0); its newborns are half as long.
    #[serde(default = "one")]
    pub division_length: f64,
    /// Death hazard δ per unit time (g/l0): each cell dies at an exponentially distributed age
    /// of mean 1/δ and is removed (`crate::removal`). 0: never.
    #[serde(default)]
    pub death_rate: f64,
}

fn one() -> f64 {
    1.0
}

impl Strain {
    /// The strain of a run without a strain table: today's model.
    pub fn wild_type() -> Strain {
        Strain { name: WILD_TYPE.into(), growth_factor: 1.0, division_length: 1.0, death_rate: 0.0 }
    }
}

/// Documentation of one key of a `[[strains]]` entry (shown by `colony run --help`).
pub struct StrainFieldDoc {
    pub name: &'static str,
    pub unit: &'static str,
    pub help: &'static str,
}

/// Every key of a `[[strains]]` entry.
pub const STRAIN_FIELDS: &[StrainFieldDoc] = &[
    StrainFieldDoc {
        name: "name",
        unit: "",
        help: "unique name (letters, digits, - _ .; not all digits); the GSD type name. Required",
    },
    StrainFieldDoc {
        name: "growth_factor",
        unit: "",
        help: "f: growth rate = f × the cell's draw from U[g/2, 3g/2]. Range > 0 (finite). Default 1",
    },
    StrainFieldDoc {
        name: "division_length",
        unit: "l0",
        help: "cells divide at this length, newborns are half of it. Range [d0, 10]. Default 1",
    },
    StrainFieldDoc {
        name: "death_rate",
        unit: "g/l0",
        help: "δ: death hazard per unit time; a cell dies at an exponential age of mean 1/δ and is removed (lineage.csv records it). Range ≥ 0 (finite). Default 0",
    },
];

/// A strain table that cannot be used, naming the entry and its key.
#[derive(Debug, thiserror::Error)]
pub enum StrainError {
    #[error("invalid value for `{field}`: {value} (expected {expected})")]
    Invalid { field: String, value: String, expected: String },
}

fn invalid(field: impl Into<String>, value: impl std::fmt::Display, expected: impl Into<String>) -> StrainError {
    StrainError::Invalid { field: field.into(), value: value.to_string(), expected: expected.into() }
}

/// Parse the TOML value of `strains` (an array of tables), checking every key's name and type
/// so that the error names `strains[k].key`; ranges are [`validate`]'s.
pub fn from_toml(value: &toml::Value) -> Result<Vec<Strain>, StrainError> {
    let toml::Value::Array(entries) = value else {
        return Err(invalid("strains", value, "an array of tables ([[strains]] entries)"));
    };
    if entries.is_empty() {
        // an empty table would silently be the wild type: say so instead
        return Err(invalid(
            "strains",
            "[]",
            "at least one [[strains]] entry (leave `strains` out for the one wild-type strain)",
        ));
    }
    let mut out = Vec::with_capacity(entries.len());
    for (k, entry) in entries.iter().enumerate() {
        let toml::Value::Table(t) = entry else {
            return Err(invalid(format!("strains[{k}]"), entry, "a table (a [[strains]] entry)"));
        };
        let mut s = Strain { name: String::new(), ..Strain::wild_type() };
        let mut named = false;
        for (key, v) in t {
            let field = format!("strains[{k}].{key}");
            let number = || match v {
                toml::Value::Float(x) => Ok(*x),
                toml::Value::Integer(i) => Ok(*i as f64),
                _ => Err(invalid(&field, v, "a number")),
            };
            match key.as_str() {
                "name" => {
                    let toml::Value::String(n) = v else { return Err(invalid(&field, v, "a string")) };
                    s.name = n.clone();
                    named = true;
                }
                "growth_factor" => s.growth_factor = number()?,
                "division_length" => s.division_length = number()?,
                "death_rate" => s.death_rate = number()?,
                _ => {
                    let names: Vec<&str> = STRAIN_FIELDS.iter().map(|f| f.name).collect();
                    return Err(invalid(&field, "(unknown key)", format!("one of: {}", names.join(", "))));
                }
            }
        }
        if !named {
            return Err(invalid(format!("strains[{k}].name"), "(none)", "a name for every strain"));
        }
        out.push(s);
    }
    Ok(out)
}

/// Check a strain table against the run's rod diameter d0; the first violation is reported.
/// An empty table is valid (it means [`Strain::wild_type`] alone).
pub fn validate(strains: &[Strain], d0: f64) -> Result<(), StrainError> {
    for (k, s) in strains.iter().enumerate() {
        let field = |key: &str| format!("strains[{k}].{key}");
        let name_ok = s.name.chars().all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
        if s.name.is_empty() || s.name.len() > MAX_NAME_BYTES || !name_ok {
            return Err(invalid(
                field("name"),
                format!("{:?}", s.name),
                format!("1 to {MAX_NAME_BYTES} letters, digits, `-`, `_` or `.`"),
            ));
        }
        if s.name.chars().all(|c| c.is_ascii_digit()) {
            return Err(invalid(
                field("name"),
                format!("{:?}", s.name),
                "a name that is not a number (a number in a CSV `strain` column is an index)",
            ));
        }
        if s.name == colony_format::codec::ROD_TYPE {
            return Err(invalid(
                field("name"),
                format!("{:?}", s.name),
                "a name other than `rod`, the one GSD type of a run without strains (a reader would take the \
                 trajectory for one without a strain table)",
            ));
        }
        if let Some(j) = strains[..k].iter().position(|o| o.name == s.name) {
            return Err(invalid(field("name"), format!("{:?}", s.name), format!("a name unlike strains[{j}]'s")));
        }
        if !(s.growth_factor.is_finite() && s.growth_factor > 0.0) {
            return Err(invalid(field("growth_factor"), s.growth_factor, "a finite number > 0"));
        }
        let l = s.division_length;
        if !(l.is_finite() && l >= d0 && l <= MAX_DIVISION_LENGTH) {
            return Err(invalid(
                field("division_length"),
                l,
                format!(
                    "a number in [d0, {MAX_DIVISION_LENGTH}] = [{d0}, {MAX_DIVISION_LENGTH}] l0 (a cell shorter than its \
                     diameter at division is no rod)"
                ),
            ));
        }
        if !(s.death_rate.is_finite() && s.death_rate >= 0.0) {
            return Err(invalid(field("death_rate"), s.death_rate, "a finite number ≥ 0"));
        }
    }
    Ok(())
}

/// The per-strain numbers the engine reads in its loops, indexed by strain.
#[derive(Clone, Debug, PartialEq)]
pub struct Traits {
    pub growth_factor: Vec<f64>,
    pub division_length: Vec<f64>,
    pub death_rate: Vec<f64>,
}

impl Traits {
    /// The traits of `strains` (an empty table: the wild type alone).
    pub fn of(strains: &[Strain]) -> Traits {
        let wild = [Strain::wild_type()];
        let table = if strains.is_empty() { &wild[..] } else { strains };
        Traits {
            growth_factor: table.iter().map(|s| s.growth_factor).collect(),
            division_length: table.iter().map(|s| s.division_length).collect(),
            death_rate: table.iter().map(|s| s.death_rate).collect(),
        }
    }

    /// Number of strains.
    pub fn len(&self) -> usize {
        self.growth_factor.len()
    }

    pub fn is_empty(&self) -> bool {
        self.growth_factor.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<Strain>, StrainError> {
        let t: toml::Table = text.parse().unwrap();
        let s = from_toml(&t["strains"])?;
        validate(&s, 0.1)?;
        Ok(s)
    }

    #[test]
    fn a_table_parses_with_defaults_for_missing_traits() {
        let s = parse("[[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"\ngrowth_factor = 1.5\ndivision_length = 2")
            .unwrap();
        assert_eq!(s[0], Strain { name: "A".into(), ..Strain::wild_type() });
        assert_eq!((s[1].growth_factor, s[1].division_length, s[1].death_rate), (1.5, 2.0, 0.0));
        let t = Traits::of(&s);
        assert_eq!((t.growth_factor, t.division_length), (vec![1.0, 1.5], vec![1.0, 2.0]));
        assert_eq!(
            Traits::of(&[]),
            Traits { growth_factor: vec![1.0], division_length: vec![1.0], death_rate: vec![0.0] }
        );
    }

    /// Every bad table is an error naming the entry and the key.
    #[test]
    fn each_invalid_field_is_named() {
        for (text, field, needle) in [
            ("strains = 3", "`strains`", "array of tables"),
            ("strains = []", "`strains`", "at least one"),
            ("strains = [1]", "`strains[0]`", "a table"),
            ("[[strains]]\ngrowth_factor = 1.0", "`strains[0].name`", "a name for every strain"),
            ("[[strains]]\nname = 3", "`strains[0].name`", "a string"),
            ("[[strains]]\nname = \"\"", "`strains[0].name`", "letters"),
            ("[[strains]]\nname = \"a b\"", "`strains[0].name`", "letters"),
            ("[[strains]]\nname = \"12\"", "`strains[0].name`", "not a number"),
            ("[[strains]]\nname = \"rod\"", "`strains[0].name`", "other than `rod`"),
            ("[[strains]]\nname = \"A\"\n[[strains]]\nname = \"A\"", "`strains[1].name`", "unlike strains[0]"),
            ("[[strains]]\nname = \"A\"\ncolour = 1", "`strains[0].colour`", "one of: name"),
            ("[[strains]]\nname = \"A\"\ngrowth_factor = \"x\"", "`strains[0].growth_factor`", "a number"),
            ("[[strains]]\nname = \"A\"\ngrowth_factor = 0", "`strains[0].growth_factor`", "> 0"),
            ("[[strains]]\nname = \"A\"\ngrowth_factor = -1.0", "`strains[0].growth_factor`", "> 0"),
            ("[[strains]]\nname = \"A\"\ngrowth_factor = inf", "`strains[0].growth_factor`", "finite"),
            ("[[strains]]\nname = \"A\"\ndivision_length = 0.05", "`strains[0].division_length`", "[0.1, 10]"),
            ("[[strains]]\nname = \"A\"\ndivision_length = 11", "`strains[0].division_length`", "[d0, 10]"),
            ("[[strains]]\nname = \"A\"\ndivision_length = nan", "`strains[0].division_length`", "[d0, 10]"),
            ("[[strains]]\nname = \"A\"\ndeath_rate = -0.1", "`strains[0].death_rate`", "≥ 0"),
            ("[[strains]]\nname = \"A\"\ndeath_rate = inf", "`strains[0].death_rate`", "finite"),
        ] {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(field) && e.contains(needle), "{text}: {e}");
        }
        // the bounds themselves are accepted: a division length of exactly d0, and of 10 l0
        parse("[[strains]]\nname = \"A\"\ndivision_length = 0.1\n[[strains]]\nname = \"B.2\"\ndivision_length = 10")
            .unwrap();
    }
}
