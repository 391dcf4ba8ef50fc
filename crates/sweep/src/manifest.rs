//! The sweep manifest: a base colony config, axes to sweep, where outputs go, and scheduler options.
//!
//! ```toml
//! name = "ar-scan"            # optional; default: the manifest's file stem
//! out = "runs/ar-scan"        # output root, relative to the manifest's directory
//! analyze = true              # optional (default false): run `colony analyze` after each run
//! group_by = ["aspect_ratio"] # optional; default: every axis except `seed`
//!
//! [base]                      # the colony config every task starts from
//! stiffness_ratio = 5e-7
//! max_cells = 25000
//!
//! [axes]                      # key -> list of values; the tasks are the cartesian product
//! aspect_ratio = [2.0, 5.0, 10.0]
//! seed = [1, 2, 3]
//! "sim.dt" = [1e-4]           # dotted keys (or [axes.sim] tables) set nested config tables
//!
//! [slurm]                     # optional
//! partition = "debug"
//! time = "02:00:00"
//! mem = "4G"
//! cpus_per_task = 1
//! throttle = 20               # at most this many array tasks at once (`--array=0-N%20`)
//! extra = ["--account=lab"]   # further sbatch options, one per entry
//! ```
//!
//! Unknown keys are an error (a typo such as `axis` must not silently sweep nothing).

use crate::error::SweepError;
use crate::fsutil::read_text;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// One sweep axis: a (possibly dotted) config key and the values it takes, in manifest order.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted path into the config, e.g. `aspect_ratio` or `sim.dt`.
    pub key: String,
    /// The values, in the order given (this order fixes task numbering).
    pub values: Vec<toml::Value>,
}

/// Options for the generated sbatch scripts. Every field is optional; absent ones are left to the cluster.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SlurmOptions {
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time` (wall-clock limit per array task, e.g. `02:00:00`).
    pub time: Option<String>,
    /// `--mem` (per array task, e.g. `4G`).
    pub mem: Option<String>,
    /// `--cpus-per-task`.
    pub cpus_per_task: Option<u32>,
    /// Maximum number of array tasks running at once (`%throttle` in `--array`).
    pub throttle: Option<u32>,
    /// Further sbatch options, one per entry, e.g. `--account=lab`.
    #[serde(default)]
    pub extra: Vec<String>,
}

/// A parsed and validated manifest, with the output root made absolute.
#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    /// Sweep name (job names, log names).
    pub name: String,
    /// Absolute output root; task `i` lives in `root/tasks/<i>`.
    pub root: PathBuf,
    /// Run `colony analyze` after each successful `colony run`.
    pub analyze: bool,
    /// Axes that define aggregation groups (the remaining axes, normally `seed`, are replicates).
    pub group_by: Vec<String>,
    /// The base config table.
    pub base: toml::Table,
    /// The axes, sorted by key (so numbering does not depend on how the TOML was written).
    pub axes: Vec<Axis>,
    /// SLURM options.
    pub slurm: SlurmOptions,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawManifest {
    name: Option<String>,
    out: Option<PathBuf>,
    #[serde(default)]
    analyze: bool,
    group_by: Option<Vec<String>>,
    #[serde(default)]
    base: toml::Table,
    #[serde(default)]
    axes: toml::Table,
    #[serde(default)]
    slurm: SlurmOptions,
}

/// Built-in manifests (`--preset`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// The seed study (Schwarzendahl & Beller 2022): aspect ratios 1..15, 10 seeds each, 25,000 rods.
    Paper,
    /// A few aspect ratios, two seeds, 400-cell colonies: a smoke test of the whole pipeline.
    Quick,
    /// Issue 19's study: one mutant (f = 0.9, 1, 1.1) at N0 = 100, aspect ratios 2, 5, 10, 20 seeds, 10,000 rods.
    Genetics,
    /// Issue 20's study: nutrient-limited colonies, one mutant (f = 1.1) at the rim at N0 = 1,000, aspect ratios
    /// 2, 5, 10, 30 seeds, 10,000 rods.
    Range,
    /// Issue 20's sectors: nutrient-limited colonies, two neutral strains 50/50 at random at N0 = 1,000, aspect
    /// ratios 2, 5, 10, 30 seeds, 10,000 rods.
    RangeMixed,
    /// Issue 20's sectors with a growth layer ≈ 3× thinner (nutrient diffusion 10): as `RangeMixed` otherwise.
    RangeMixedThin,
    /// Issue 20's surfing with a growth layer ≈ 3× thinner (nutrient diffusion 10): as `Range` otherwise.
    RangeThin,
}

impl Preset {
    /// Every preset.
    pub const ALL: [Preset; 7] = [
        Preset::Paper,
        Preset::Quick,
        Preset::Genetics,
        Preset::Range,
        Preset::RangeMixed,
        Preset::RangeMixedThin,
        Preset::RangeThin,
    ];

    /// The preset's manifest text (its `out` is relative to the current directory).
    pub fn manifest_text(self) -> &'static str {
        match self {
            Preset::Paper => include_str!("presets/paper.toml"),
            Preset::Quick => include_str!("presets/quick.toml"),
            Preset::Genetics => include_str!("presets/genetics.toml"),
            Preset::Range => include_str!("presets/range.toml"),
            Preset::RangeMixed => include_str!("presets/range-mixed.toml"),
            Preset::RangeMixedThin => include_str!("presets/range-mixed-thin.toml"),
            Preset::RangeThin => include_str!("presets/range-thin.toml"),
        }
    }

    /// The preset's name as used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Quick => "quick",
            Preset::Genetics => "genetics",
            Preset::Range => "range",
            Preset::RangeMixed => "range-mixed",
            Preset::RangeMixedThin => "range-mixed-thin",
            Preset::RangeThin => "range-thin",
        }
    }
}

impl Manifest {
    /// Reads and validates a manifest file; a relative `out` is taken relative to the file's directory.
    /// `out_override` (from `--out`) replaces `out`, relative to the current directory.
    pub fn load(path: &Path, out_override: Option<&Path>) -> Result<Manifest, SweepError> {
        let text = read_text(path)?;
        let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "sweep".into());
        Manifest::parse(&text, path, dir, &stem, out_override)
    }

    /// Loads a built-in preset; `out` (default `sweep-<preset>`) is relative to the current directory.
    pub fn preset(preset: Preset, out_override: Option<&Path>) -> Result<Manifest, SweepError> {
        let label = PathBuf::from(format!("<preset {}>", preset.name()));
        Manifest::parse(preset.manifest_text(), &label, Path::new("."), preset.name(), out_override)
    }

    /// Parses manifest text. `label` names it in errors, `dir` anchors a relative `out`,
    /// `default_name` is used when the manifest has no `name`.
    pub fn parse(
        text: &str,
        label: &Path,
        dir: &Path,
        default_name: &str,
        out_override: Option<&Path>,
    ) -> Result<Manifest, SweepError> {
        let raw: RawManifest = toml::from_str(text)
            .map_err(|e| SweepError::ManifestParse { path: label.to_path_buf(), message: e.to_string() })?;
        let name = raw.name.unwrap_or_else(|| default_name.to_string());
        check_word("name", &name)?;
        let root = match (out_override, raw.out) {
            (Some(o), _) => absolute(Path::new("."), o)?,
            (None, Some(o)) => absolute(dir, &o)?,
            (None, None) => return Err(SweepError::invalid("out", "missing: give `out = \"DIR\"` or --out DIR")),
        };
        let mut axes = Vec::new();
        flatten_axes("", &raw.axes, &mut axes)?;
        axes.sort_by(|a, b| a.key.cmp(&b.key));
        let group_by = match raw.group_by {
            Some(g) => {
                for k in &g {
                    if !axes.iter().any(|a| &a.key == k) {
                        return Err(SweepError::invalid("group_by", format!("`{k}` is not an axis")));
                    }
                }
                g
            }
            None => axes.iter().filter(|a| a.key != "seed").map(|a| a.key.clone()).collect(),
        };
        check_slurm(&raw.slurm)?;
        let m = Manifest { name, root, analyze: raw.analyze, group_by, base: raw.base, axes, slurm: raw.slurm };
        // Every task config must be constructible (dotted axes must not collide with non-table base values).
        for axis in &m.axes {
            let mut probe = m.base.clone();
            set_dotted(&mut probe, &axis.key, axis.values[0].clone())?;
        }
        Ok(m)
    }

    /// The manifest as TOML with an absolute `out`: the frozen copy written to `root/manifest.toml`,
    /// which array tasks read (so presets and later edits of the original cannot change a queued sweep).
    pub fn to_toml_string(&self) -> String {
        let mut t = toml::Table::new();
        t.insert("name".into(), toml::Value::String(self.name.clone()));
        t.insert("out".into(), toml::Value::String(self.root.to_string_lossy().into_owned()));
        t.insert("analyze".into(), toml::Value::Boolean(self.analyze));
        t.insert(
            "group_by".into(),
            toml::Value::Array(self.group_by.iter().cloned().map(toml::Value::String).collect()),
        );
        t.insert("base".into(), toml::Value::Table(self.base.clone()));
        let mut axes = toml::Table::new();
        for a in &self.axes {
            axes.insert(a.key.clone(), toml::Value::Array(a.values.clone()));
        }
        t.insert("axes".into(), toml::Value::Table(axes));
        if let Ok(toml::Value::Table(s)) = toml::Value::try_from(&self.slurm) {
            t.insert("slurm".into(), toml::Value::Table(s));
        }
        toml::to_string(&t).expect("a toml::Table always serializes")
    }

    /// Path of the frozen manifest copy.
    pub fn frozen_path(&self) -> PathBuf {
        self.root.join("manifest.toml")
    }
}

/// Sets `table[a][b][c] = value` for the dotted key `a.b.c`, creating intermediate tables. A
/// component `name[k]` (e.g. `strains[1].growth_factor`) selects element k, counted from 0, of the
/// array of tables `name`, which the base must already hold (an axis changes one trait of a strain
/// the base declares; it cannot create strains).
///
/// Errors if an intermediate key exists and is not a table, or an indexed element is missing.
pub fn set_dotted(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), SweepError> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(SweepError::invalid(format!("axes.{key}"), "empty component in dotted key"));
    }
    let mut t = table;
    for (i, part) in parts[..parts.len() - 1].iter().enumerate() {
        let here = parts[..=i].join(".");
        let inner = match indexed(part) {
            Some((name, k)) => {
                let k = k.ok_or_else(|| {
                    SweepError::invalid(
                        format!("axes.{key}"),
                        format!("`{part}`: the index must be a number, as `strains[1]`"),
                    )
                })?;
                match t.get_mut(name) {
                    Some(toml::Value::Array(items)) => {
                        let n = items.len();
                        items.get_mut(k).ok_or_else(|| {
                            SweepError::invalid(
                                format!("axes.{key}"),
                                format!("base.{name} has {n} element(s), so it has no element [{k}]"),
                            )
                        })?
                    }
                    _ => {
                        return Err(SweepError::invalid(
                            format!("axes.{key}"),
                            format!(
                                "base.{name} is not an array of tables (declare it in [base], e.g. [[base.{name}]])"
                            ),
                        ))
                    }
                }
            }
            None => t.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new())),
        };
        t = match inner {
            toml::Value::Table(inner) => inner,
            _ => {
                return Err(SweepError::invalid(
                    format!("axes.{key}"),
                    format!("base.{here} is not a table, so it cannot hold `{}`", parts[i + 1]),
                ))
            }
        };
    }
    t.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

/// `name[k]` → (name, Some(k)); `name[x]` with a non-number → (name, None); anything else → None.
fn indexed(part: &str) -> Option<(&str, Option<usize>)> {
    let (name, rest) = part.split_once('[')?;
    let k = rest.strip_suffix(']')?;
    Some((name, k.parse().ok()))
}

fn flatten_axes(prefix: &str, table: &toml::Table, out: &mut Vec<Axis>) -> Result<(), SweepError> {
    for (k, v) in table {
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(inner) => flatten_axes(&key, inner, out)?,
            toml::Value::Array(values) => {
                let field = format!("axes.{key}");
                if values.is_empty() {
                    return Err(SweepError::invalid(field, "an axis needs at least one value"));
                }
                let mut seen: Vec<String> = Vec::new();
                for val in values {
                    if matches!(val, toml::Value::Array(_) | toml::Value::Table(_)) {
                        return Err(SweepError::invalid(field, "axis values must be numbers, strings or booleans"));
                    }
                    let s = val.to_string();
                    if seen.contains(&s) {
                        return Err(SweepError::invalid(field, format!("value {s} is listed twice")));
                    }
                    seen.push(s);
                }
                out.push(Axis { key, values: values.clone() });
            }
            other => {
                return Err(SweepError::invalid(
                    format!("axes.{key}"),
                    format!("must be a list of values, e.g. [{other}], not a single {}", other.type_str()),
                ))
            }
        }
    }
    Ok(())
}

/// Values that end up on `#SBATCH` lines must be single shell-safe words.
fn check_word(field: &str, s: &str) -> Result<(), SweepError> {
    let ok = !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || "-_.:+=,/@%".contains(c));
    if ok {
        Ok(())
    } else {
        Err(SweepError::invalid(field, format!("{s:?} must be one word of letters, digits and -_.:+=,/@%")))
    }
}

fn check_slurm(s: &SlurmOptions) -> Result<(), SweepError> {
    for (f, v) in [("slurm.partition", &s.partition), ("slurm.time", &s.time), ("slurm.mem", &s.mem)] {
        if let Some(v) = v {
            check_word(f, v)?;
        }
    }
    for (f, v) in [("slurm.cpus_per_task", s.cpus_per_task), ("slurm.throttle", s.throttle)] {
        if v == Some(0) {
            return Err(SweepError::invalid(f, "must be at least 1"));
        }
    }
    for e in &s.extra {
        if !e.starts_with('-') || e.contains('\n') {
            return Err(SweepError::invalid("slurm.extra", format!("{e:?} is not an sbatch option (--name=value)")));
        }
        check_word("slurm.extra", e)?;
    }
    Ok(())
}

fn absolute(dir: &Path, p: &Path) -> Result<PathBuf, SweepError> {
    let joined = if p.is_absolute() { p.to_path_buf() } else { dir.join(p) };
    if joined.is_absolute() {
        return Ok(normalize(&joined));
    }
    let cwd = std::env::current_dir().map_err(|e| SweepError::io("reading current directory", ".", e))?;
    Ok(normalize(&cwd.join(joined)))
}

/// Removes `.` components and folds `..` lexically, so the same root is spelled the same way everywhere.
fn normalize(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Manifest, SweepError> {
        Manifest::parse(text, Path::new("m.toml"), Path::new("/data/sweeps"), "m", None)
    }

    #[test]
    fn relative_out_is_anchored_at_the_manifest_directory() {
        let m = parse("out = \"../runs/a\"\n[axes]\nseed=[1]").unwrap();
        assert_eq!(m.root, PathBuf::from("/data/runs/a"));
        assert_eq!(m.name, "m");
    }

    #[test]
    fn axes_are_sorted_and_group_by_defaults_to_non_seed_axes() {
        let m = parse("out='o'\n[axes]\nseed=[1,2]\naspect_ratio=[2.0,5.0]\n[axes.sim]\ndt=[0.1]").unwrap();
        let keys: Vec<_> = m.axes.iter().map(|a| a.key.as_str()).collect();
        assert_eq!(keys, ["aspect_ratio", "seed", "sim.dt"]);
        assert_eq!(m.group_by, ["aspect_ratio", "sim.dt"]);
    }

    #[test]
    fn unknown_manifest_key_is_an_error_with_position() {
        let e = parse("out='o'\naxis = 3\n").unwrap_err().to_string();
        assert!(e.contains("axis") && e.contains("line 2"), "{e}");
    }

    #[test]
    fn bad_axes_are_rejected_naming_the_field() {
        for (text, needle) in [
            ("out='o'\n[axes]\nseed=3", "axes.seed"),
            ("out='o'\n[axes]\nseed=[]", "at least one"),
            ("out='o'\n[axes]\nseed=[1,1]", "twice"),
            ("out='o'\n[axes]\nseed=[[1]]", "numbers, strings"),
            ("out='o'\ngroup_by=['x']\n[axes]\nseed=[1]", "group_by"),
            ("out='o'\n[base]\nsim=1\n[axes]\n'sim.dt'=[1]", "base.sim is not a table"),
            ("out='o'\n[slurm]\nthrottle=0", "slurm.throttle"),
            ("out='o'\n[slurm]\npartition='a b'", "slurm.partition"),
            ("[axes]\nseed=[1]", "out"),
        ] {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(needle), "{text:?} gave {e}");
        }
    }

    #[test]
    fn set_dotted_indexes_an_array_of_tables() {
        let mut t: toml::Table = toml::from_str("[[strains]]\nname = 'wild'\n[[strains]]\nname = 'mutant'").unwrap();
        set_dotted(&mut t, "strains[1].growth_factor", toml::Value::Float(1.1)).unwrap();
        assert_eq!(t["strains"][1]["growth_factor"].as_float(), Some(1.1));
        assert_eq!(t["strains"][1]["name"].as_str(), Some("mutant"));
        assert!(t["strains"][0].get("growth_factor").is_none());
        let e = set_dotted(&mut t, "strains[2].growth_factor", toml::Value::Float(1.0)).unwrap_err().to_string();
        assert!(e.contains("axes.strains[2].growth_factor") && e.contains("2 element(s)"), "{e}");
        let e = set_dotted(&mut t, "other[0].x", toml::Value::Float(1.0)).unwrap_err().to_string();
        assert!(e.contains("not an array of tables"), "{e}");
        let e = set_dotted(&mut t, "strains[a].x", toml::Value::Float(1.0)).unwrap_err().to_string();
        assert!(e.contains("index must be a number"), "{e}");
    }

    #[test]
    fn set_dotted_creates_nested_tables() {
        let mut t = toml::Table::new();
        set_dotted(&mut t, "a.b.c", toml::Value::Integer(3)).unwrap();
        assert_eq!(t["a"]["b"]["c"].as_integer(), Some(3));
    }

    #[test]
    fn frozen_copy_parses_back_to_the_same_manifest() {
        let m = parse(
            "out='o'\nanalyze=true\n[base]\nx=1.5\n[base.sim]\ndt=0.1\n[axes]\nseed=[1,2]\n'sim.k'=['a','b']\n\
             [slurm]\npartition='debug'\nthrottle=3\nextra=['--account=x']",
        )
        .unwrap();
        let again = Manifest::parse(&m.to_toml_string(), Path::new("f"), Path::new("/elsewhere"), "z", None).unwrap();
        assert_eq!(again, m);
    }

    #[test]
    fn presets_parse() {
        for p in Preset::ALL {
            let m = Manifest::preset(p, Some(Path::new("/tmp/x"))).unwrap();
            let groups = if p == Preset::Genetics {
                &["aspect_ratio", "strains[1].growth_factor"][..]
            } else {
                &["aspect_ratio"]
            };
            assert_eq!(m.group_by, groups);
            assert!(m.axes.iter().any(|a| a.key == "seed"));
        }
    }
}
