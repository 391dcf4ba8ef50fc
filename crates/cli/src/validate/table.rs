//! table.md: per aspect ratio and statistic, explicit mean ± SE, each implicit
//! column mean ± SE and (implicit − explicit)/combined SE; then the wall time
//! per integrator. Built from the rows of runs.csv that the plan asks for.

use super::plan::Plan;
use super::record::{Row, RunKey, Side, STATS};
use super::stats::{mean_se, normalised_difference};
use std::fmt::Write;

/// `v` with 4 significant digits (fixed notation between 1e-4 and 1e5, else scientific).
pub fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if (-4..5).contains(&mag) {
        format!("{v:.*}", (3 - mag).max(0) as usize)
    } else {
        format!("{v:.3e}")
    }
}

/// "mean ± SE", both with the decimals of the mean; "(k/n)" when only k of the n runs define it.
fn cell(values: &[Option<f64>]) -> (String, (Option<f64>, Option<f64>)) {
    let defined: Vec<f64> = values.iter().flatten().copied().collect();
    let ms = mean_se(&defined);
    let mut s = match ms {
        (None, _) => "—".to_string(),
        (Some(m), None) => sig(m),
        (Some(m), Some(se)) => {
            let mag = m.abs().max(se).log10().floor() as i32;
            if m == 0.0 && se == 0.0 {
                "0 ± 0".to_string()
            } else if (-4..5).contains(&mag) {
                let d = (3 - mag).max(0) as usize;
                format!("{m:.d$} ± {se:.d$}")
            } else {
                format!("{m:.3e} ± {se:.2e}")
            }
        }
    };
    if defined.len() < values.len() {
        let _ = write!(s, " ({}/{})", defined.len(), values.len());
    }
    (s, ms)
}

fn column_name(side: Side, gps: Option<f64>) -> String {
    match gps {
        Some(g) if side == Side::Implicit => format!("implicit, gps {g} d0"),
        _ => side.name().to_string(),
    }
}

/// The markdown table of `plan` from `rows`.
pub fn render(plan: &Plan, rows: &[Row]) -> String {
    let find = |k: &RunKey| rows.iter().find(|r| r.key == *k);
    let c = &plan.config;
    let mut out = String::new();
    let list = |v: &[String]| if v.is_empty() { "(none)".to_string() } else { format!("`{}`", v.join(" ")) };
    let (reference, compared) = plan.columns();
    let by_gps = reference.0 == Side::Implicit;
    let _ = writeln!(
        out,
        "{}",
        if by_gps {
            "# Implicit integrator: convergence in the step bound\n"
        } else {
            "# Explicit vs implicit integrator\n"
        }
    );
    let _ =
        writeln!(
        out,
        "Colonies grown from one rod to N = {} cells, seeds 1–{}; alleles assigned at the first state with N ≥ {}. \
         --set {}; --explicit-set {}; --implicit-set {}.\n",
        c.cells, plan.seeds, c.allele_cells, list(&c.set), list(&c.explicit_set), list(&c.implicit_set)
    );
    let _ = writeln!(
        out,
        "Entries: mean ± standard error over seeds ((k/n): defined in k of n runs); {} \
         gps = implicit_growth_per_step.\n",
        if by_gps {
            format!("no explicit runs; Δ/SE = (column − reference)/√(SE² + SE_ref²), the reference being the smallest bound, {}.", column_name(reference.0, reference.1))
        } else {
            "Δ/SE = (implicit − explicit)/√(SE_e² + SE_i²).".to_string()
        }
    );
    // columns: the reference (explicit, or the implicit column of the smallest gps), then the others
    let mut cols: Vec<(Side, Option<f64>)> = vec![reference];
    cols.extend(compared);
    let mut totals = vec![(0.0f64, 0usize); cols.len()];
    for &aspect in &plan.aspects {
        let runs: Vec<Vec<Option<&Row>>> = cols
            .iter()
            .map(|&(side, gps)| (1..=plan.seeds).map(|seed| find(&RunKey { aspect, seed, side, gps })).collect())
            .collect();
        let _ = writeln!(out, "## Aspect ratio {aspect}\n");
        let mut head = format!(
            "| statistic | {}{} |",
            column_name(reference.0, reference.1),
            if by_gps { " (reference)" } else { "" }
        );
        let mut rule = "|---|---|".to_string();
        for &(side, gps) in &cols[1..] {
            let _ = write!(head, " {} | Δ/SE |", column_name(side, gps));
            rule.push_str("---|---|");
        }
        let _ = writeln!(out, "{head}\n{rule}");
        for (q, stat) in STATS.iter().enumerate() {
            let values: Vec<Vec<Option<f64>>> =
                runs.iter().map(|col| col.iter().flatten().map(|r| r.stats[q]).collect()).collect();
            let (ex, ex_ms) = cell(&values[0]);
            let _ = write!(out, "| {} | {ex} |", stat.label);
            for v in &values[1..] {
                let (im, im_ms) = cell(v);
                let z = normalised_difference(ex_ms, im_ms).map(|z| format!("{z:.2}")).unwrap_or_else(|| "—".into());
                let _ = write!(out, " {im} | {z} |");
            }
            out.push('\n');
        }
        let done: Vec<String> =
            runs.iter().map(|col| format!("{}/{}", col.iter().flatten().count(), col.len())).collect();
        let steps: Vec<String> = runs
            .iter()
            .map(|col| cell(&col.iter().flatten().map(|r| Some(r.steps as f64)).collect::<Vec<_>>()).0)
            .collect();
        let walls: Vec<f64> = runs.iter().map(|col| col.iter().flatten().fold(0.0, |a, r| a + r.wall_s)).collect();
        for (k, col) in runs.iter().enumerate() {
            totals[k].0 += walls[k];
            totals[k].1 += col.iter().flatten().count();
        }
        for (label, vals) in [
            ("runs done / planned", done),
            ("steps", steps),
            ("growth wall time, all seeds (s)", walls.iter().map(|w| format!("{w:.2}")).collect()),
        ] {
            let _ = write!(out, "| {label} | {} |", vals[0]);
            for v in &vals[1..] {
                // the Δ/SE cell stays empty
                let _ = write!(out, " {v} | |");
            }
            out.push('\n');
        }
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "## Total growth wall time per integrator\n\n| integrator | runs | wall time (s) |\n|---|---|---|"
    );
    for (k, &(side, gps)) in cols.iter().enumerate() {
        let _ = writeln!(out, "| {} | {} | {:.2} |", column_name(side, gps), totals[k].1, totals[k].0);
    }
    let _ = writeln!(out, "\nWall times are measured inside each run (growth only, analysis excluded); runs share the threads, so they are comparable within this table only.");
    out
}

#[cfg(test)]
mod tests {
    use super::super::plan::{Config, Plan};
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(2.45301), "2.453");
        assert_eq!(sig(0.000712), "0.0007120");
        assert_eq!(sig(1234.5), "1234");
        assert_eq!(sig(123456.0), "1.235e5");
        assert_eq!(sig(0.0), "0");
    }

    #[test]
    fn table_of_hand_made_rows() {
        let plan = Plan {
            config: Config {
                cells: 10,
                allele_cells: 5,
                set: vec![],
                implicit_set: vec![],
                explicit_set: vec![],
                reference: Side::Explicit,
                checkpoint_every: None,
            },
            aspects: vec![5.0],
            seeds: 2,
            gps: vec![0.1],
            runs: vec![],
        };
        let row = |seed, side, gps: Option<f64>, v: f64| Row {
            key: RunKey { aspect: 5.0, seed, side, gps },
            stats: (0..STATS.len()).map(|q| if q == 10 && seed == 2 { None } else { Some(v) }).collect(),
            steps: 10,
            wall_s: 1.5,
            diagnostics: String::new(),
        };
        // explicit 1, 3 (mean 2, SE 1); implicit 2, 6 (mean 4, SE 2): Δ/SE = 2/√5 = 0.89
        let rows = vec![
            row(1, Side::Explicit, None, 1.0),
            row(2, Side::Explicit, None, 3.0),
            row(1, Side::Implicit, Some(0.1), 2.0),
            row(2, Side::Implicit, Some(0.1), 6.0),
        ];
        let t = render(&plan, &rows);
        let line = t.lines().find(|l| l.starts_with("| global nematic order S |")).unwrap();
        assert_eq!(line, "| global nematic order S | 2.000 ± 1.000 | 4.000 ± 2.000 | 0.89 |");
        // the correlation length is missing in seed 2: one value, no SE, no Δ/SE
        let line = t.lines().find(|l| l.contains("correlation length")).unwrap();
        assert!(line.contains("1.000 (1/2)") && line.contains("2.000 (1/2)") && line.ends_with("| — |"), "{line}");
        for s in STATS {
            assert!(t.contains(s.label), "{}", s.label);
        }
        assert!(t.contains("| explicit | 2 | 3.00 |") && t.contains("| implicit, gps 0.1 d0 | 2 | 3.00 |"), "{t}");
        // no rows yet: nothing done, zero (not −0) wall time
        let t = render(&plan, &[]);
        assert!(
            t.contains("| runs done / planned | 0/2 | 0/2 | |")
                && t.contains("| growth wall time, all seeds (s) | 0.00 | 0.00 | |"),
            "{t}"
        );
    }

    #[test]
    fn table_against_the_smallest_step_bound() {
        let plan = Plan {
            config: Config {
                cells: 10,
                allele_cells: 5,
                set: vec![],
                implicit_set: vec![],
                explicit_set: vec![],
                reference: Side::Implicit,
                checkpoint_every: None,
            },
            aspects: vec![5.0],
            seeds: 2,
            gps: vec![0.1, 0.025],
            runs: vec![],
        };
        let row = |seed, gps: f64, v: f64| Row {
            key: RunKey { aspect: 5.0, seed, side: Side::Implicit, gps: Some(gps) },
            stats: vec![Some(v); STATS.len()],
            steps: 10,
            wall_s: 1.0,
            diagnostics: String::new(),
        };
        // reference gps 0.025: 1, 3 (mean 2, SE 1); gps 0.1: 2, 6 (mean 4, SE 2): Δ/SE = 2/√5 = 0.89
        let rows = vec![row(1, 0.025, 1.0), row(2, 0.025, 3.0), row(1, 0.1, 2.0), row(2, 0.1, 6.0)];
        let t = render(&plan, &rows);
        assert!(t.contains("| statistic | implicit, gps 0.025 d0 (reference) | implicit, gps 0.1 d0 | Δ/SE |"), "{t}");
        let line = t.lines().find(|l| l.starts_with("| global nematic order S |")).unwrap();
        assert_eq!(line, "| global nematic order S | 2.000 ± 1.000 | 4.000 ± 2.000 | 0.89 |");
        assert!(!t.contains("| explicit |") && t.contains("no explicit runs"), "{t}");
    }
}
