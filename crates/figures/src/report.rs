//! `colony report`: one HTML page, `report/index.html`, with the runs' parameters, the
//! summary numbers and every panel. The PNGs are embedded as `data:` URIs, so the page
//! is one self-contained file that opens from the file system; the PNG and SVG files
//! stay beside it and are linked relatively.

use crate::context::RunContext;
use crate::error::FiguresError;
use crate::figures::{draw_panels, open_runs, FigureRequest};
use crate::panels::RunSet;
use crate::source::RunSource;
use crate::style::fmt_num;
use crate::tables::RunTables;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub struct ReportOutcome {
    pub index: PathBuf,
    pub failed_panels: usize,
}

// HTML escaping: the SVG writer's XML escaping is valid HTML5 as well.
use colony_render::svg::escape;

fn num(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.digits$}"),
        _ => "–".into(),
    }
}

/// Summary numbers of one run at its chosen frame (rows of label, value).
pub fn summary_rows(src: &RunSource, with_defects: bool) -> Vec<(String, String)> {
    match src {
        RunSource::Trajectory(c) => trajectory_rows(c, with_defects),
        RunSource::Tables(t) => table_rows(t, with_defects),
    }
}

/// [`summary_rows`] computed from the trajectory.
fn trajectory_rows(c: &RunContext, with_defects: bool) -> Vec<(String, String)> {
    let mut rows = vec![
        ("aspect ratio l₀/d₀".to_string(), fmt_num(c.run.aspect_ratio())),
        ("frames".into(), c.run.frame_count().to_string()),
        ("time t / (l₀/g)".into(), format!("{:.3}", c.run.times[c.frame])),
        ("cells N".into(), c.run.counts[c.frame].to_string()),
    ];
    match c.order() {
        Ok(o) => {
            rows.push(("global nematic order S".into(), format!("{:.3}", o.s)));
            rows.push(("correlation length (⟨cos 2Δθ⟩ = 1/e) / l₀".into(), num(o.correlation_length, 3)));
        }
        Err(e) => rows.push(("g_N(r)".into(), format!("not computed: {e}"))),
    }
    match c.tau() {
        Ok(t) => rows
            .push(("τ̄ ± s.d. of τ_i".into(), format!("{} ± {}", num(t.summary.tau_mean, 3), num(t.summary.tau_sd, 3)))),
        Err(e) => rows.push(("τ̄".into(), format!("not computed: {e}"))),
    }
    match c.h0() {
        Ok(Some((m, s))) => {
            rows.push(("H₀ ± s.d. over 10 allele assignments / l₀⁻¹".into(), format!("{m:.3} ± {s:.3}")))
        }
        Ok(None) => rows.push(("H₀".into(), "– (fewer than 100 cells)".into())),
        Err(e) => rows.push(("H₀".into(), format!("not computed: {e}"))),
    }
    if with_defects {
        if let Ok(d) = c.defects() {
            let p = d.iter().filter(|d| d.charge > 0.0).count();
            rows.push(("defects in the frame (+1/2, −1/2)".into(), format!("{p}, {}", d.len() - p)));
        }
        if let Ok(a) = c.tracks() {
            rows.push(("defect tracks".into(), a.tracks.len().to_string()));
            rows.push((
                "mean speed +1/2, −1/2 / g".into(),
                format!("{}, {}", num(Some(a.plus.speed_track.mean), 3), num(Some(a.minus.speed_track.mean), 3)),
            ));
            rows.push((
                "mean v·p of +1/2 (trajectory, field) / g".into(),
                format!("{}, {}", num(Some(a.plus.heading_track.mean), 3), num(Some(a.plus.heading_field.mean), 3)),
            ));
            rows.push((
                "MSD exponent +1/2, −1/2".into(),
                format!("{}, {}", num(a.msd_plus.exponent, 2), num(a.msd_minus.exponent, 2)),
            ));
        }
    }
    rows
}

/// [`summary_rows`] read from the analysis tables: the last analysed frame's row of
/// frames.csv, and summary.json for the defects.
fn table_rows(t: &RunTables, with_defects: bool) -> Vec<(String, String)> {
    let f = t.last();
    let mut rows = vec![
        ("source".to_string(), "analysis tables (no trajectory)".to_string()),
        ("aspect ratio l₀/d₀".to_string(), fmt_num(t.aspect_ratio())),
        ("frames analysed".into(), t.frames.len().to_string()),
        ("time t / (l₀/g)".into(), format!("{:.3}", f.time)),
        ("cells N".into(), f.n_cells.to_string()),
        ("global nematic order S".into(), format!("{:.3}", f.s)),
        ("correlation length (⟨cos 2Δθ⟩ = 1/e) / l₀".into(), num(f.correlation_length, 3)),
        ("τ̄ ± s.d. of τ_i".into(), format!("{} ± {}", num(f.tau_mean, 3), num(f.tau_sd, 3))),
        ("H₀ ± s.d. over 10 allele assignments / l₀⁻¹".into(), format!("{} ± {}", num(f.h0, 3), num(f.h0_sd, 3))),
    ];
    if with_defects && t.defects.is_some() {
        let v = |k: &str| t.summary_value(k);
        let pair = |a: &str, b: &str, d: usize| format!("{}, {}", num(v(a), d), num(v(b), d));
        rows.push(("defects in the frame (+1/2, −1/2)".into(), pair("defects_plus", "defects_minus", 0)));
        let tracks = v("tracks_plus").zip(v("tracks_minus")).map(|(p, m)| p + m);
        rows.push(("defect tracks".into(), num(tracks, 0)));
        rows.push(("mean speed +1/2, −1/2 / g".into(), pair("speed_track_plus_mean", "speed_track_minus_mean", 3)));
        rows.push((
            "mean v·p of +1/2 (trajectory, field) / g".into(),
            pair("heading_track_plus_mean", "heading_field_plus_mean", 3),
        ));
        rows.push(("MSD exponent +1/2, −1/2".into(), pair("msd_exponent_plus", "msd_exponent_minus", 2)));
    }
    rows
}

fn table(rows: &[(String, String)]) -> String {
    let mut s = String::from("<table>\n");
    for (k, v) in rows {
        let _ = writeln!(s, "<tr><th>{}</th><td>{}</td></tr>", escape(k), escape(v));
    }
    s.push_str("</table>\n");
    s
}

fn params_rows(c: &RunSource) -> Vec<(String, String)> {
    let mut rows = vec![("directory".to_string(), c.dir().display().to_string())];
    if let Some(j) = c.run_json().map(|r| serde_json::to_value(r).expect("run.json serializes")) {
        for key in
            ["colony_version", "status", "stop_reason", "seed", "integrator", "wall_time_s", "steps", "divisions"]
        {
            if let Some(v) = j.get(key) {
                rows.push((key.to_string(), json_text(v)));
            }
        }
        if let Some(serde_json::Value::Object(p)) = j.get("params") {
            for (k, v) in p {
                rows.push((format!("params.{k}"), json_text(v)));
            }
        }
    } else {
        rows.push((colony_format::layout::RUN_JSON.into(), "missing".into()));
    }
    rows
}

fn json_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

const STYLE: &str = "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}\
h1{font-size:1.6em}h2{font-size:1.25em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.8em}\
table{border-collapse:collapse;margin:.5em 0}th,td{border:1px solid #ddd;padding:.25em .6em;text-align:left;font-size:.9em}\
th{background:#f4f4f4;font-weight:normal}figure{display:inline-block;width:48%;margin:.5%;vertical-align:top}\
figure img{width:100%;border:1px solid #eee}figcaption{font-size:.85em;color:#444}.skip{color:#888;font-size:.85em}";

/// Draw every panel into `out` and write `out/index.html`.
pub fn write_report(req: &FigureRequest, out: &Path) -> Result<ReportOutcome, FiguresError> {
    let set = open_runs(&req.dirs, req.frame)?;
    let results = draw_panels(&set, req, out)?;
    let mut h = String::new();
    let _ = write!(h, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>colony report</title><style>{STYLE}</style></head><body>\n");
    let r = set.reference();
    let _ = writeln!(
        h,
        "<h1>colony report: {}</h1>\n<p>Figures of Schwarzendahl &amp; Beller (2022), Figs. 2–6, from {} run{}. Lengths in l₀ (division length), time in l₀/g. Made by <code>colony report</code>; <code>colony figures</code> writes the same panels.</p>",
        escape(&r.dir().display().to_string()),
        set.runs.len(),
        if set.runs.len() == 1 { "" } else { "s" }
    );
    runs_section(&mut h, &set);
    let _ = writeln!(h, "<h2>Panels</h2>");
    let mut failed = 0;
    for p in &results {
        match (&p.skipped, p.failed) {
            (None, _) => {
                let png = p.files.iter().find(|f| f.extension().is_some_and(|e| e == "png"));
                let svg = p.files.iter().find(|f| f.extension().is_some_and(|e| e == "svg"));
                let src = match png {
                    Some(f) => format!(
                        "data:image/png;base64,{}",
                        crate::base64::encode(&std::fs::read(f).map_err(FiguresError::io(f))?)
                    ),
                    None => String::new(),
                };
                let link = |f: Option<&PathBuf>, name: &str| {
                    f.and_then(|f| f.file_name())
                        .map(|n| format!(" <a href=\"{0}\">{name}</a>", escape(&n.to_string_lossy())))
                        .unwrap_or_default()
                };
                let _ = writeln!(
                    h,
                    "<figure id=\"{id}\"><img alt=\"{id}\" src=\"{src}\"><figcaption><b>{id}</b>: {cap}{png}{svg}</figcaption></figure>",
                    id = p.id,
                    cap = escape(p.caption),
                    png = link(png, "PNG"),
                    svg = link(svg, "SVG"),
                );
            }
            (Some(why), f) => {
                failed += f as usize;
                let _ = writeln!(
                    h,
                    "<p class=\"skip\"><b>{}</b>: {}{}</p>",
                    p.id,
                    if f { "failed: " } else { "" },
                    escape(why)
                );
            }
        }
    }
    h.push_str("</body></html>\n");
    let index = out.join("index.html");
    std::fs::write(&index, h).map_err(FiguresError::io(&index))?;
    Ok(ReportOutcome { index, failed_panels: failed })
}

fn runs_section(h: &mut String, set: &RunSet) {
    let r = set.reference();
    if !set.is_multi() {
        let _ = writeln!(h, "<h2>Summary</h2>\n{}", table(&summary_rows(r, true)));
        let _ = writeln!(h, "<h2>Parameters</h2>\n{}", table(&params_rows(r)));
        return;
    }
    let _ = writeln!(h, "<h2>Runs</h2>\n<table><tr><th>run</th><th>l₀/d₀</th><th>seed</th><th>N</th><th>t / (l₀/g)</th><th>τ̄ ± s.d.</th><th>H₀ ± s.d.</th></tr>");
    for c in &set.runs {
        let tau = c.tau_bar().ok().map(|(m, s)| format!("{} ± {}", num(m, 3), num(s, 3))).unwrap_or_else(|| "–".into());
        let h0 = c.h0().ok().flatten().map(|(m, s)| format!("{m:.3} ± {s:.3}")).unwrap_or_else(|| "–".into());
        let seed = c.param("seed").map(json_text).unwrap_or_else(|| "–".into());
        let (time, cells) = c.time_and_cells();
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td><td>{}</td><td>{}</td></tr>",
            escape(&c.dir().display().to_string()),
            fmt_num(c.aspect_ratio()),
            escape(&seed),
            cells,
            time,
            tau,
            h0
        );
    }
    h.push_str("</table>\n");
    let _ = writeln!(
        h,
        "<h2>Summary of the reference run (largest aspect ratio: Figs. 2–4)</h2>\n{}",
        table(&summary_rows(r, true))
    );
    let _ = writeln!(h, "<h2>Parameters of the reference run</h2>\n{}", table(&params_rows(r)));
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn escapes_markup() {
        assert_eq!(escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
    }
}
