//! `colony run`: parameters from defaults ← config file ← flags, validated
//! before anything is written; then a fresh run or a resumed one.

use crate::progress::Reporter;
use crate::UsageError;
use anyhow::Result;
use clap::{Arg, ArgAction, ArgMatches, Command};
use colony_format::layout::CHECKPOINT;
use colony_format::lock::RunLock;
use colony_sim::active_set::ACTIVE_SET_FIELDS;
use colony_sim::assignment::ASSIGN_FIELDS;
use colony_sim::nutrient::config::NUTRIENT_FIELDS;
use colony_sim::outflow::OUTFLOW_FIELDS;
use colony_sim::params::{Params, FIELDS};
use colony_sim::run;
use colony_sim::strain::STRAIN_FIELDS;
use std::path::{Path, PathBuf};

pub const DEFAULT_OUT: &str = "runs/default";

fn flag(name: &str) -> String {
    name.replace('_', "-")
}

/// The keys of a `[[strains]]` entry, for `--help` (the table is in the config file only).
fn strain_help() -> String {
    let mut h = String::from(
        "Strains (config file only; docs/MODEL.md \"Strains\"): [[strains]] entries, the first one the founders'\n\
         strain unless --initial rods.csv has a `strain` column (a name or an index). Keys:\n",
    );
    for f in STRAIN_FIELDS {
        let unit = if f.unit.is_empty() { String::new() } else { format!(" [{}]", f.unit) };
        h.push_str(&format!("  {}{unit}: {}\n", f.name, f.help));
    }
    if let Some(m) = FIELDS.iter().find(|f| f.name == "mutation") {
        h.push_str(&format!("mutation = [[…], …] [{}]: {}\n", m.unit, m.help));
    }
    h.push_str("[assign_strains] (strains given to the live cells once, at N0 cells). Keys:\n");
    for (name, help) in ASSIGN_FIELDS {
        h.push_str(&format!("  {name}: {help}\n"));
    }
    if let Some(w) = FIELDS.iter().find(|f| f.name == "walls") {
        h.push_str(&format!(
            "Walls (config file only; docs/MODEL.md \"Walls and obstacles\") [{}]: {}\n",
            w.unit, w.help
        ));
    }
    h.push_str("[outflow] (an open boundary, config file only: docs/MODEL.md \"Outflow boundaries\"). Keys:\n");
    for (name, help) in OUTFLOW_FIELDS {
        h.push_str(&format!("  {name}: {help}\n"));
    }
    h.push_str("[nutrient] (nutrient-limited growth; docs/MODEL.md \"Nutrient-limited growth\"). Keys:\n");
    for (name, unit, help) in NUTRIENT_FIELDS {
        let unit = if unit.is_empty() { String::new() } else { format!(" [{unit}]") };
        h.push_str(&format!("  {name}{unit}: {help}\n"));
    }
    h.push_str(
        "[active_set] (implicit only: cells at rest sleep; docs/MODEL.md \"Active set (sleeping cells)\"). Keys:\n",
    );
    for (name, unit, help) in ACTIVE_SET_FIELDS {
        h.push_str(&format!("  {name} [{unit}]: {help}\n"));
    }
    h
}

pub fn command() -> Command {
    let mut c = Command::new("run")
        .about("Grow a colony from its initial condition, writing trajectory.gsd, lineage.csv and run.json")
        .args_override_self(true)
        .after_help(format!(
            "Units: lengths in l0 (division length), time in l0/g (g = mean growth rate), friction ζ = 1.\n\
             Precedence: built-in defaults < --config FILE.toml < flags. Unknown keys, wrong types and\n\
             out-of-range values are errors (exit code 2) and nothing is written.\n\n{}",
            strain_help()
        ))
        .arg(
            Arg::new("config")
                .long("config")
                .value_name("FILE.toml")
                .value_parser(clap::value_parser!(PathBuf))
                .help("TOML file of parameters (same names as the flags, with underscores)"),
        )
        .arg(
            Arg::new("out")
                .long("out")
                .value_name("DIR")
                .value_parser(clap::value_parser!(PathBuf))
                .help(format!("output directory [default: {DEFAULT_OUT}]")),
        )
        .arg(
            Arg::new("force")
                .long("force")
                .action(ArgAction::SetTrue)
                .help("replace the outputs of an existing run in --out"),
        )
        .arg(
            Arg::new("resume")
                .long("resume")
                .value_name("DIR")
                .value_parser(clap::value_parser!(PathBuf))
                .conflicts_with_all(["config", "out", "force"])
                .help(
                    "continue the killed run in DIR from its last checkpoint (bit-identical to an uninterrupted run)",
                ),
        )
        .arg(
            Arg::new("extend")
                .long("extend")
                .value_name("DIR")
                .value_parser(clap::value_parser!(PathBuf))
                .conflicts_with_all(["config", "out", "force", "resume"])
                .help(
                    "grow the run in DIR on from its last state to new limits, given by --max-cells and/or \
                     --max-time (its frames kept; docs/OUTPUT.md \"Extending a run\")",
                ),
        )
        .arg(Arg::new("quiet").long("quiet").short('q').action(ArgAction::SetTrue).help("no progress output"));
    for f in FIELDS {
        // initial_csv is spelled `--initial PATH`; the strain table and the mutation matrix are
        // arrays, set in the config file only (and documented after the flags)
        if ["initial_csv", "strains", "mutation", "assign_strains", "walls", "outflow", "nutrient", "active_set"]
            .contains(&f.name)
        {
            continue;
        }
        let unit = if f.unit.is_empty() { String::new() } else { format!(" [{}]", f.unit) };
        let mut help = format!("{}{unit}", f.help);
        if f.name == "initial" {
            help.push_str("; or a path to a CSV of rods (x, y, theta, length, optional strain), which implies csv");
        }
        // an extension changes the limits only
        let excludes: &[&str] =
            if ["max_cells", "max_time"].contains(&f.name) { &["resume"] } else { &["resume", "extend"] };
        c = c.arg(
            Arg::new(f.name)
                .allow_hyphen_values(true)
                .long(Box::leak(flag(f.name).into_boxed_str()) as &str)
                .value_name("VALUE")
                .help(help)
                .conflicts_with_all(excludes),
        );
    }
    c
}

/// Interpret a flag value as TOML (number, bool), falling back to a string.
fn toml_value(text: &str) -> toml::Value {
    if let Ok(v) = text.parse::<i64>() {
        return toml::Value::Integer(v);
    }
    if let Ok(v) = text.parse::<f64>() {
        return toml::Value::Float(v);
    }
    match text {
        "true" => toml::Value::Boolean(true),
        "false" => toml::Value::Boolean(false),
        _ => toml::Value::String(text.to_string()),
    }
}

/// Defaults ← config ← flags, validated.
pub fn params_from(m: &ArgMatches) -> Result<Params> {
    let mut table = toml::Table::new();
    if let Some(path) = m.get_one::<PathBuf>("config") {
        use std::io::Read;
        // at most 1 MiB: a config is a few hundred bytes, and /dev/zero never ends
        const MAX_CONFIG_BYTES: u64 = 1 << 20;
        let cannot = |e: std::io::Error| UsageError(format!("cannot read config {}: {e}", path.display()));
        let mut bytes = Vec::new();
        std::fs::File::open(path).and_then(|f| f.take(MAX_CONFIG_BYTES + 1).read_to_end(&mut bytes)).map_err(cannot)?;
        if bytes.len() as u64 > MAX_CONFIG_BYTES {
            return Err(UsageError(format!(
                "config {} is larger than 1 MiB (a parameter file is a few hundred bytes)",
                path.display()
            ))
            .into());
        }
        let text = String::from_utf8(bytes).map_err(|_| {
            cannot(std::io::Error::new(std::io::ErrorKind::InvalidData, "stream did not contain valid UTF-8"))
        })?;
        table = text.parse::<toml::Table>().map_err(|e| {
            let line = e.span().map(|s| text[..s.start].lines().count().max(1)).unwrap_or(1);
            UsageError(format!("{}:{line}: {}", path.display(), e.message()))
        })?;
    }
    for f in FIELDS {
        if let Some(v) = m.try_get_one::<String>(f.name).ok().flatten() {
            if f.name == "initial" && !["single", "plus-half-defect", "minus-half-defect", "csv"].contains(&v.as_str())
            {
                table.insert("initial".into(), toml::Value::String("csv".into()));
                table.insert("initial_csv".into(), toml::Value::String(v.clone()));
                continue;
            }
            // integers for float fields (--aspect-ratio 5) are widened by Params::from_toml_table
            table.insert(f.name.to_string(), toml_value(v));
        }
    }
    let params = Params::from_toml_table(table).map_err(|e| UsageError(e.to_string()))?;
    Ok(params)
}

/// The run directory named by `flag` must hold a checkpoint (exit 2 otherwise).
fn require_checkpoint(flag: &str, dir: &Path) -> Result<()> {
    if dir.join(CHECKPOINT).exists() {
        Ok(())
    } else {
        Err(UsageError(format!("{flag} {}: no {CHECKPOINT} there (not a colony run directory?)", dir.display())).into())
    }
}

/// `--extend DIR`: the new limits from `--max-cells` / `--max-time`, then [`run::extend`]; a
/// refused extension is bad input (exit 2) and leaves DIR as it was.
fn extend(m: &ArgMatches, dir: &Path, cb: &mut (dyn FnMut(&run::Progress) + Send)) -> Result<run::RunSummary> {
    require_checkpoint("--extend", dir)?;
    let value = |name: &str| m.try_get_one::<String>(name).ok().flatten().cloned();
    let max_cells = match value("max_cells") {
        Some(v) => Some(v.parse::<u64>().map_err(|_| UsageError(format!("--max-cells {v}: expected an integer ≥ 1")))?),
        None => None,
    };
    let max_time = match value("max_time") {
        Some(v) => {
            Some(v.parse::<f64>().map_err(|_| UsageError(format!("--max-time {v}: expected a number > 0 (l0/g)")))?)
        }
        None => None,
    };
    if max_cells.is_none() && max_time.is_none() {
        return Err(UsageError(format!(
            "--extend {}: give the new limit, --max-cells N and/or --max-time T",
            dir.display()
        ))
        .into());
    }
    let limits = run::Limits { max_cells, max_time };
    run::extend(dir, &limits, cb).map_err(|e| {
        if e.is_bad_input() {
            anyhow::Error::new(UsageError(format!("--extend {}: {e}", dir.display())))
        } else {
            anyhow::Error::new(e)
        }
    })
}

/// Make `out` ready for a fresh run and take its lock ([`run::prepare_fresh`]); a wrong directory is bad input
/// (exit 2), a directory another `colony run` writes is refused with the holder named (exit 1).
fn prepare_out(out: &Path, force: bool) -> Result<RunLock> {
    let lock = run::prepare_fresh(out, force).map_err(|e| -> anyhow::Error {
        match e {
            run::FreshDirError::NotADirectory(_) => UsageError(format!("--out {e}")).into(),
            e if e.is_bad_input() => UsageError(e.to_string()).into(),
            run::FreshDirError::Locked(l) => l.into(),
            e => e.into(),
        }
    })?;
    if !lock.is_exclusive() {
        eprintln!(
            "warning: {}: this file system has no file locks; nothing stops a second writer in this directory",
            out.display()
        );
    }
    Ok(lock)
}

pub fn execute(m: &ArgMatches) -> Result<()> {
    let quiet = m.get_flag("quiet");
    let mut reporter = Reporter::new();
    let mut cb = |p: &run::Progress| {
        if !quiet {
            reporter.update(p)
        }
    };
    let summary = if let Some(dir) = m.get_one::<PathBuf>("extend") {
        extend(m, dir, &mut cb)?
    } else if let Some(dir) = m.get_one::<PathBuf>("resume") {
        require_checkpoint("--resume", dir)?;
        // a checkpoint that fails its checks is bad input: the user named it
        run::resume(dir, &mut cb).map_err(|e| match e {
            run::RunError::Checkpoint(_) => anyhow::Error::new(UsageError(e.to_string())),
            e => anyhow::Error::new(e),
        })?
    } else {
        let params = params_from(m)?;
        // build the initial condition before touching the file system: a bad CSV writes nothing
        let state = colony_sim::initial::initial_state(&params).map_err(|e| UsageError(e.to_string()))?;
        let out = m.get_one::<PathBuf>("out").cloned().unwrap_or_else(|| PathBuf::from(DEFAULT_OUT));
        let lock = prepare_out(&out, m.get_flag("force"))?;
        if !quiet {
            eprintln!(
                "colony run: aspect ratio {}, stiffness ratio {:e}, up to {} cells, seed {}, {} threads → {}",
                params.aspect_ratio,
                params.stiffness_ratio,
                params.max_cells,
                params.seed,
                rayon::current_num_threads(),
                out.display()
            );
        }
        run::start(params, state, &lock, &mut cb)?
    };
    if !quiet {
        reporter.finish();
        eprintln!(
            "done: {} cells at t = {:.4} l0/g after {} steps, {} frames, {:.1} s wall ({})",
            summary.cells, summary.time, summary.steps, summary.frames, summary.wall_time_s, summary.stop_reason
        );
    }
    Ok(())
}
