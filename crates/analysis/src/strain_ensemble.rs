//! Strain fates across an ensemble of runs: per strain the fraction of runs where it fixed and
//! where it went extinct, each with its Wilson 95 % interval, the mean time to either, and the
//! mean ± standard error of its final fraction (docs/ANALYSIS.md, "Strains").

use crate::strains::StrainFate;
use serde::Serialize;
use std::io::Write;

/// The two-sided 95 % normal quantile z = Φ⁻¹(0.975).
pub const Z_95: f64 = 1.959_963_984_540_054;

/// Wilson's score interval for a binomial proportion: k successes in n trials, normal quantile
/// z. Unlike p̂ ± z·√(p̂(1−p̂)/n) it stays inside [0, 1] and is not empty at k = 0 or k = n,
/// which is where ensembles of fixations mostly are. `None` for n = 0.
pub fn wilson_interval(k: usize, n: usize, z: f64) -> Option<(f64, f64)> {
    if n == 0 {
        return None;
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Some(((centre - half).max(0.0), (centre + half).min(1.0)))
}

/// Mean and standard error of the mean (sample standard deviation with n − 1, over √n); the
/// error is `None` below two values, the mean below one.
pub fn mean_and_se(values: &[f64]) -> (Option<f64>, Option<f64>) {
    let n = values.len() as f64;
    if values.is_empty() {
        return (None, None);
    }
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (Some(mean), None);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (Some(mean), Some((var / n).sqrt()))
}

/// One strain's statistics over the runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnsembleStrain {
    pub name: String,
    pub runs: usize,
    pub fixed: usize,
    pub fixation_probability: f64,
    /// Wilson 95 % interval of `fixation_probability`.
    pub fixation_ci: (f64, f64),
    pub extinct: usize,
    pub extinction_probability: f64,
    pub extinction_ci: (f64, f64),
    /// Over the runs where it fixed (went extinct).
    pub fixation_time_mean: Option<f64>,
    pub fixation_time_se: Option<f64>,
    pub extinction_time_mean: Option<f64>,
    pub extinction_time_se: Option<f64>,
    /// Over the runs whose last frame is not empty.
    pub final_fraction_mean: Option<f64>,
    pub final_fraction_se: Option<f64>,
}

/// The statistics of each strain from the fates of every run (`runs[r][k]`: run r's strain k,
/// every run with the same table). Needs at least one run.
pub fn ensemble_statistics(runs: &[Vec<StrainFate>]) -> Vec<EnsembleStrain> {
    let n = runs.len();
    let strains = runs.first().map_or(0, Vec::len);
    (0..strains)
        .map(|k| {
            let of = |f: fn(&StrainFate) -> Option<f64>| runs.iter().filter_map(|r| f(&r[k])).collect::<Vec<f64>>();
            let fix = of(|f| f.fixation_time);
            let ext = of(|f| f.extinction_time);
            let (fix_mean, fix_se) = mean_and_se(&fix);
            let (ext_mean, ext_se) = mean_and_se(&ext);
            let (frac_mean, frac_se) = mean_and_se(&of(|f| f.final_fraction));
            EnsembleStrain {
                name: runs[0][k].name.clone(),
                runs: n,
                fixed: fix.len(),
                fixation_probability: fix.len() as f64 / n as f64,
                fixation_ci: wilson_interval(fix.len(), n, Z_95).expect("runs"),
                extinct: ext.len(),
                extinction_probability: ext.len() as f64 / n as f64,
                extinction_ci: wilson_interval(ext.len(), n, Z_95).expect("runs"),
                fixation_time_mean: fix_mean,
                fixation_time_se: fix_se,
                extinction_time_mean: ext_mean,
                extinction_time_se: ext_se,
                final_fraction_mean: frac_mean,
                final_fraction_se: frac_se,
            }
        })
        .collect()
}

/// `strains_ensemble.csv`: one row per strain, the fields of [`EnsembleStrain`] (intervals as
/// `_low`/`_high` columns; empty where undefined).
pub fn write_ensemble_csv(rows: &[EnsembleStrain], w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(
        w,
        "strain,runs,fixed,fixation_probability,fixation_ci_low,fixation_ci_high,extinct,extinction_probability,\
         extinction_ci_low,extinction_ci_high,fixation_time_mean,fixation_time_se,extinction_time_mean,\
         extinction_time_se,final_fraction_mean,final_fraction_se"
    )?;
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for r in rows {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.name,
            r.runs,
            r.fixed,
            r.fixation_probability,
            r.fixation_ci.0,
            r.fixation_ci.1,
            r.extinct,
            r.extinction_probability,
            r.extinction_ci.0,
            r.extinction_ci.1,
            opt(r.fixation_time_mean),
            opt(r.fixation_time_se),
            opt(r.extinction_time_mean),
            opt(r.extinction_time_se),
            opt(r.final_fraction_mean),
            opt(r.final_fraction_se)
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_scipy() {
        // scipy 1.17.1: scipy.stats.binomtest(k, n).proportion_ci(0.95, method="wilson")
        let scipy = [
            (0, 1, 0.0, 0.7934506856227626),
            (2, 3, 0.20765960080204782, 0.9385080552796038),
            (1, 3, 0.06149194472039626, 0.7923403991979523),
            (7, 10, 0.39677814746114526, 0.892208732593699),
            (0, 20, 0.0, 0.16112515805281935),
            (20, 20, 0.8388748419471808, 1.0),
            (37, 100, 0.28182360534324535, 0.4677947041905709),
        ];
        for (k, n, lo, hi) in scipy {
            let (l, h) = wilson_interval(k, n, Z_95).unwrap();
            assert!((l - lo).abs() < 1e-12 && (h - hi).abs() < 1e-12, "{k}/{n}: ({l}, {h}) vs ({lo}, {hi})");
        }
        assert_eq!(wilson_interval(0, 0, Z_95), None);
    }

    #[test]
    fn mean_and_standard_error() {
        assert_eq!(mean_and_se(&[]), (None, None));
        assert_eq!(mean_and_se(&[0.25]), (Some(0.25), None));
        // 1, 1, 0: mean 2/3, sample variance 1/3, s.e. √(1/9) = 1/3
        let (m, se) = mean_and_se(&[1.0, 1.0, 0.0]);
        assert!((m.unwrap() - 2.0 / 3.0).abs() < 1e-15 && (se.unwrap() - 1.0 / 3.0).abs() < 1e-15);
    }

    fn fate(fix: Option<f64>, ext: Option<f64>, frac: f64) -> StrainFate {
        StrainFate {
            name: "B".into(),
            fixation_time: fix,
            extinction_time: ext,
            final_count: 0,
            final_fraction: Some(frac),
        }
    }

    #[test]
    fn counts_runs_per_strain() {
        let runs =
            vec![vec![fate(Some(1.0), None, 1.0)], vec![fate(Some(2.0), None, 1.0)], vec![fate(None, Some(0.5), 0.0)]];
        let s = &ensemble_statistics(&runs)[0];
        assert_eq!((s.runs, s.fixed, s.extinct), (3, 2, 1));
        assert_eq!(s.fixation_ci, wilson_interval(2, 3, Z_95).unwrap());
        assert_eq!((s.fixation_time_mean, s.fixation_time_se), (Some(1.5), Some(0.5)));
        assert_eq!((s.extinction_time_mean, s.extinction_time_se), (Some(0.5), None));
    }
}
