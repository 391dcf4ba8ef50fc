//! Writing an [`Analysis`]: CSV tables, `summary.json`, `params.json` (grids are written
//! by [`crate::pipeline::analyze`] while the fields are in memory). Every file and column
//! is described in docs/ANALYSIS.md, "Outputs".

use crate::alleles::{write_given_mixing_csv, write_mixing_csv};
use crate::analyze_error::AnalyzeError;
use crate::defects::write_defects_csv;
use crate::phylo::{write_tau_cells_csv, write_tau_time_csv};
use crate::pipeline::{Analysis, MixingOutcome};
use crate::tracking::{write_motion_csv, Histogram, MotionDistributions};
use serde_json::{Map, Value};
use std::io::Write;
use std::path::Path;

/// Creates `path` and runs `f` on a buffered writer, mapping errors to [`AnalyzeError::Write`].
fn write_file(path: &Path, f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), AnalyzeError> {
    let run = || -> std::io::Result<()> {
        let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
        f(&mut w)?;
        w.flush()
    };
    run().map_err(AnalyzeError::write(path))
}

fn opt(v: Option<f64>) -> String {
    v.filter(|v| v.is_finite()).map(|v| v.to_string()).unwrap_or_default()
}

/// A JSON number, or null for None/NaN/±inf.
fn num(v: Option<f64>) -> Value {
    v.filter(|v| v.is_finite()).and_then(serde_json::Number::from_f64).map_or(Value::Null, Value::Number)
}

fn mean(v: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (s, n) = v.into_iter().filter(|x| x.is_finite()).fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| s / n as f64)
}

/// (H0, H0_sd, H0_pairs, H0_pairs_sd) of one frame.
type MixingRow = (Option<f64>, Option<f64>, Option<f64>, Option<f64>);

/// Per frame H0 statistics at analysed frame position k.
fn mixing_at(a: &Analysis, k: usize) -> Option<MixingRow> {
    match a.mixing.as_ref()? {
        MixingOutcome::Given(v) => v.iter().find(|(j, _)| *j == k).map(|(_, m)| (m.h0, None, m.h0_pairs, None)),
        MixingOutcome::Ensemble(r) => {
            let t = a.frames[k].time;
            r.frames.iter().find(|f| f.time == t).map(|f| (f.h0_mean, f.h0_sd, f.h0_pairs_mean, f.h0_pairs_sd))
        }
    }
}

/// Writes every table and `summary.json` into `out` (created if needed).
pub fn write_outputs(a: &Analysis, out: &Path) -> Result<(), AnalyzeError> {
    std::fs::create_dir_all(out).map_err(AnalyzeError::write(out))?;
    write_file(&out.join("frames.csv"), |w| write_frames_csv(a, w))?;
    write_file(&out.join("defects.csv"), |w| {
        writeln!(w, "{}", crate::defects::DEFECT_CSV_HEADER)?;
        for (k, f) in a.defects.iter().enumerate() {
            write_defects_csv(&mut *w, a.frames[k].index, f.time, &f.defects, false)?;
        }
        Ok(())
    })?;
    // Track rows carry the analysed-frame position; the table reports the source index.
    let mut motion = a.motion.clone();
    for m in &mut motion {
        m.frame = a.frames[m.frame].index;
    }
    write_file(&out.join("tracks.csv"), |w| write_motion_csv(w, &motion))?;
    write_file(&out.join("msd_plus.csv"), |w| a.msd_plus.write_csv(w))?;
    write_file(&out.join("msd_minus.csv"), |w| a.msd_minus.write_csv(w))?;
    let hist = out.join("distributions");
    std::fs::create_dir_all(&hist).map_err(AnalyzeError::write(&hist))?;
    for (tag, d) in [("plus", &a.plus), ("minus", &a.minus)] {
        for (name, h) in histograms(d) {
            write_file(&hist.join(format!("{tag}_{name}.csv")), |w| h.write_csv(w))?;
        }
    }
    let last = a.frames.last().expect("analysis has frames");
    write_file(&out.join("order.csv"), |w| crate::order::write_order_csv(&last.order, w))?;
    if let Some(t) = &last.tau {
        write_file(&out.join("tau_cells.csv"), |w| write_tau_cells_csv(t, w))?;
        let rows: Vec<_> = a.frames.iter().filter_map(|f| f.tau.as_ref().map(|t| t.summary.clone())).collect();
        write_file(&out.join("tau_time.csv"), |w| write_tau_time_csv(&rows, w))?;
    }
    match &a.mixing {
        Some(MixingOutcome::Ensemble(r)) => write_file(&out.join("mixing.csv"), |w| write_mixing_csv(r, w))?,
        Some(MixingOutcome::Given(v)) => write_file(&out.join("mixing.csv"), |w| {
            write_given_mixing_csv(v.iter().map(|(k, m)| (a.frames[*k].time, a.frames[*k].n_cells, m)), w)
        })?,
        None => {}
    }
    if !a.ftle.is_empty() {
        write_file(&out.join("ftle.csv"), |w| {
            writeln!(w, "frame_first,frame_last,t0,duration,n,mean,median,std,max,dilation_rate,mean_relative")?;
            for (f0, f1, r) in &a.ftle {
                let p = &r.params;
                writeln!(
                    w,
                    "{f0},{f1},{},{},{},{},{},{},{},{},{}",
                    p.t0,
                    p.duration,
                    r.n,
                    opt(Some(r.mean)),
                    opt(Some(r.median)),
                    opt(Some(r.std)),
                    opt(Some(r.max)),
                    r.dilation_rate,
                    opt(Some(r.mean_relative))
                )?;
            }
            Ok(())
        })?;
    }
    if let Some(s) = &a.strains {
        write_file(&out.join("strains.csv"), |w| s.write_csv(w))?;
    }
    let params = serde_json::to_string_pretty(&a.params).map_err(|e| AnalyzeError::Failure(e.to_string()))?;
    write_file(&out.join("params.json"), |w| writeln!(w, "{params}"))?;
    let summary =
        serde_json::to_string_pretty(&Value::Object(summary(a))).map_err(|e| AnalyzeError::Failure(e.to_string()))?;
    write_file(&out.join(colony_format::layout::SUMMARY), |w| writeln!(w, "{summary}"))
}

/// The histograms of one charge with their file-name stems (v·p only for +1/2).
fn histograms(d: &MotionDistributions) -> Vec<(&'static str, &Histogram)> {
    let mut v = vec![
        ("speed_track", &d.speed_track),
        ("speed_field", &d.speed_field),
        ("radial_track", &d.radial_track),
        ("radial_field", &d.radial_field),
    ];
    if d.charge > 0.0 {
        v.extend([
            ("heading_track", &d.heading_track),
            ("heading_field", &d.heading_field),
            ("heading_angle", &d.heading_angle),
        ]);
    }
    v
}

/// `frames.csv`: one row per analysed frame.
pub fn write_frames_csv(a: &Analysis, w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(w, "frame,time,n_cells,S,director,correlation_length,S_field_mean,defects_plus,defects_minus,mask_area,rod_area,tau_mean,tau_sd,H0,H0_sd,H0_pairs,H0_pairs_sd")?;
    for (k, f) in a.frames.iter().enumerate() {
        let (np, nm) = counts(a, k);
        let (tm, ts) = f.tau.as_ref().map_or((None, None), |t| (t.summary.tau_mean, t.summary.tau_sd));
        let (h, hs, hp, hps) = mixing_at(a, k).unwrap_or((None, None, None, None));
        writeln!(
            w,
            "{},{},{},{},{},{},{},{np},{nm},{},{},{},{},{},{},{},{}",
            f.index,
            f.time,
            f.n_cells,
            f.order.s,
            f.order.director,
            opt(f.order.correlation_length),
            opt(Some(f.s_field_mean)),
            f.mask_area,
            f.rod_area,
            opt(tm),
            opt(ts),
            opt(h),
            opt(hs),
            opt(hp),
            opt(hps)
        )?;
    }
    Ok(())
}

/// (+1/2, −1/2) defect counts of analysed frame k.
fn counts(a: &Analysis, k: usize) -> (usize, usize) {
    let d = &a.defects[k].defects;
    (d.iter().filter(|d| d.charge > 0.0).count(), d.iter().filter(|d| d.charge < 0.0).count())
}

/// The named numbers of `summary.json` (null where undefined); see docs/ANALYSIS.md.
pub fn summary(a: &Analysis) -> Map<String, Value> {
    let mut m = Map::new();
    let mut put = |k: &str, v: Option<f64>| {
        m.insert(k.to_string(), num(v));
    };
    let n = a.frames.len();
    let last = &a.frames[n - 1];
    put("n_frames", Some(n as f64));
    put("frame_first", Some(a.frames[0].index as f64));
    put("frame_last", Some(last.index as f64));
    put("time_first", Some(a.frames[0].time));
    put("time", Some(last.time));
    put("n_cells", Some(last.n_cells as f64));
    put("mask_area", Some(last.mask_area));
    put("rod_area", Some(last.rod_area));
    // order
    put("S", Some(last.order.s));
    put("S_mean", mean(a.frames.iter().map(|f| f.order.s)));
    put("director", Some(last.order.director));
    put("S_field_mean", Some(last.s_field_mean));
    put("correlation_length", last.order.correlation_length);
    put("correlation_length_mean", mean(a.frames.iter().filter_map(|f| f.order.correlation_length)));
    // defects
    let (np, nm) = counts(a, n - 1);
    put("defects_plus", Some(np as f64));
    put("defects_minus", Some(nm as f64));
    put("defects_plus_mean", mean((0..n).map(|k| counts(a, k).0 as f64)));
    put("defects_minus_mean", mean((0..n).map(|k| counts(a, k).1 as f64)));
    put("tracks_plus", Some(a.tracks.iter().filter(|t| t.charge > 0.0).count() as f64));
    put("tracks_minus", Some(a.tracks.iter().filter(|t| t.charge < 0.0).count() as f64));
    for (tag, d) in [("plus", &a.plus), ("minus", &a.minus)] {
        for (name, h) in histograms(d) {
            if name == "heading_angle" {
                continue;
            }
            put(&format!("{name}_{tag}_mean"), Some(h.mean));
        }
    }
    // heading angle relative to r̂: mean cosine (1: heading outwards, −1: inwards)
    put("heading_radial_cos_plus_mean", mean(a.motion.iter().filter_map(|r| r.heading_angle).map(f64::cos)));
    put("msd_exponent_plus", a.msd_plus.exponent);
    put("msd_exponent_minus", a.msd_minus.exponent);
    put("msd_prefactor_plus", a.msd_plus.prefactor);
    put("msd_prefactor_minus", a.msd_minus.prefactor);
    // phylogenetic distance
    let tau = last.tau.as_ref().map(|t| &t.summary);
    put("tau_bar", tau.and_then(|t| t.tau_mean));
    put("tau_sd", tau.and_then(|t| t.tau_sd));
    put("r_cut", tau.map(|t| t.r_cut));
    put("tau_bar_mean", mean(a.frames.iter().filter_map(|f| f.tau.as_ref()?.summary.tau_mean)));
    // heterozygosity at the last frame where it was measured
    let measured = (0..n).rev().find_map(|k| mixing_at(a, k).map(|v| (k, v)));
    put("H0_time", measured.map(|(k, _)| a.frames[k].time));
    let v = measured.map(|(_, v)| v).unwrap_or((None, None, None, None));
    put("H0_mean", v.0);
    put("H0_sd", v.1);
    put("H0_pairs_mean", v.2);
    put("H0_pairs_sd", v.3);
    put(
        "H0_ensemble",
        match &a.mixing {
            Some(MixingOutcome::Ensemble(r)) => Some(r.params.ensemble as f64),
            Some(MixingOutcome::Given(_)) => Some(1.0),
            None => None,
        },
    );
    // Lyapunov exponents: means over windows
    let w = &a.ftle;
    put("ftle_windows", Some(w.len() as f64));
    put("ftle_mean", mean(w.iter().map(|(_, _, r)| r.mean)));
    put("ftle_median", mean(w.iter().map(|(_, _, r)| r.median)));
    put("ftle_max", w.iter().map(|(_, _, r)| r.max).filter(|v| v.is_finite()).reduce(f64::max));
    put("dilation_rate", mean(w.iter().map(|(_, _, r)| r.dilation_rate)));
    put("ftle_relative_mean", mean(w.iter().map(|(_, _, r)| r.mean_relative)));
    // only a run with a strain table has the key, so the summary of any other run is unchanged
    if let Some(s) = &a.strains {
        m.insert("strains".into(), s.fates_json());
    }
    m
}
