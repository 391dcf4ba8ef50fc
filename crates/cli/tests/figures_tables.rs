//! `colony figures` and `colony report` on runs known only by their `colony analyze` tables
//! (a study commits run.json and analysis/ without trajectory.gsd and lineage.csv): the
//! across-run panels drawn from the tables are byte for byte those drawn from the
//! trajectories; the maps are skipped with the reason; a malformed table is exit code 2
//! naming its file, line and column.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn colony(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_colony")).args(args).output().expect("spawn colony")
}

fn ok(args: &[&str]) -> String {
    let out = colony(args);
    assert!(out.status.success(), "colony {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// The panels drawn across runs; fig2a (a map) shows which path drew them.
const PANELS: &str = "fig2a,fig3f,fig4,fig5d,fig5e,fig6c";
const ACROSS_RUN: [&str; 9] = [
    "fig3f_orientational_order",
    "fig4a_defect_speed",
    "fig4b_radial_velocity",
    "fig4c_heading_velocity",
    "fig4d_heading_angle",
    "fig4e_defect_msd",
    "fig5d_tau_time",
    "fig5e_tau_vs_aspect_ratio",
    "fig6c_h0_vs_aspect_ratio",
];

/// A sweep root with three analysed runs (aspect ratio 5 with seeds 1 and 2, so Fig. 4 pools
/// two runs and Figs. 5e/6c take an s.d. over seeds; aspect ratio 2 with seed 1), each
/// about 100 frames (so τ̄(t) samples 40 of them), and beside it the same sweep with only
/// run.json and the small tables of analysis/, as docs/reproduction commits them.
struct Fixture {
    _tmp: tempfile::TempDir,
    full: PathBuf,
    tables: PathBuf,
}

fn fixture() -> Fixture {
    let tmp = tempfile::tempdir().unwrap();
    let (full, tables) = (tmp.path().join("full"), tmp.path().join("tables"));
    for (task, a, seed) in [("0000", "5", "1"), ("0001", "5", "2"), ("0002", "2", "1")] {
        let run = full.join("tasks").join(task).join("run");
        let r = run.to_str().unwrap();
        ok(&["run", "-q", "--aspect-ratio", a, "--seed", seed, "--max-cells", "400", "--out", r]);
        ok(&["analyze", "-q", r]);
        let dst = tables.join("tasks").join(task).join("run");
        std::fs::create_dir_all(dst.join("analysis/distributions")).unwrap();
        std::fs::copy(run.join("run.json"), dst.join("run.json")).unwrap();
        for e in std::fs::read_dir(run.join("analysis")).unwrap() {
            let p = e.unwrap().path();
            // the grids and per-cell τ are what a study does not commit
            let name = p.file_name().unwrap().to_str().unwrap().to_string();
            if p.is_file() && name != "tau_cells.csv" {
                std::fs::copy(&p, dst.join("analysis").join(&name)).unwrap();
            }
        }
        for e in std::fs::read_dir(run.join("analysis/distributions")).unwrap() {
            let p = e.unwrap().path();
            std::fs::copy(&p, dst.join("analysis/distributions").join(p.file_name().unwrap())).unwrap();
        }
    }
    Fixture { _tmp: tmp, full, tables }
}

fn copy_dir(src: &Path, dst: &Path) {
    std::fs::create_dir_all(dst).unwrap();
    for e in std::fs::read_dir(src).unwrap() {
        let p = e.unwrap().path();
        let to = dst.join(p.file_name().unwrap());
        if p.is_dir() {
            copy_dir(&p, &to);
        } else {
            std::fs::copy(&p, &to).unwrap();
        }
    }
}

/// One fixture (three runs: a minute of a debug build) for the three checks.
#[test]
fn runs_known_only_by_their_tables() {
    let f = fixture();
    across_run_panels_from_the_tables_are_those_from_the_trajectories(&f);
    a_report_of_tables_only_lists_every_run_and_its_panels(&f);
    a_malformed_table_is_exit_code_2_naming_file_line_and_column(&f);
}

fn across_run_panels_from_the_tables_are_those_from_the_trajectories(f: &Fixture) {
    let out = tempfile::tempdir().unwrap();
    let (a, b) = (out.path().join("from_trajectories"), out.path().join("from_tables"));
    let said_a = ok(&["figures", f.full.to_str().unwrap(), "--panels", PANELS, "--out", a.to_str().unwrap()]);
    let said_b = ok(&["figures", f.tables.to_str().unwrap(), "--panels", PANELS, "--out", b.to_str().unwrap()]);
    // the trajectories draw the map, the tables skip it with the reason (exit 0 for both)
    assert!(a.join("fig2a_colony_orientation.png").is_file(), "{said_a}");
    assert!(!b.join("fig2a_colony_orientation.png").exists());
    let skip = said_b.lines().find(|l| l.starts_with("fig2a")).unwrap();
    assert!(skip.contains("skipped") && skip.contains("has no trajectory.gsd"), "{skip}");
    for id in ACROSS_RUN {
        for ext in ["svg", "png"] {
            let name = format!("{id}.{ext}");
            let (x, y) = (std::fs::read(a.join(&name)).unwrap(), std::fs::read(b.join(&name)).unwrap());
            assert!(x == y, "{name} differs between the trajectory and the table path");
        }
        let svg = std::fs::read_to_string(a.join(format!("{id}.svg"))).unwrap();
        assert!(!svg.contains("no data"), "{id} has no data: the comparison would be empty");
    }
    // Fig. 4 pooled both seeds of the largest aspect ratio
    let fig4a = std::fs::read_to_string(b.join("fig4a_defect_speed.svg")).unwrap();
    assert!(fig4a.contains("(2 runs)"), "title of fig4a");
}

fn a_report_of_tables_only_lists_every_run_and_its_panels(f: &Fixture) {
    let out = tempfile::tempdir().unwrap();
    let rep = out.path().join("report");
    ok(&["report", f.tables.to_str().unwrap(), "--out", rep.to_str().unwrap()]);
    let html = std::fs::read_to_string(rep.join("index.html")).unwrap();
    for task in ["0000", "0001", "0002"] {
        assert!(html.contains(&format!("tasks/{task}/run</td>")), "run {task} in the table of runs");
    }
    assert!(html.contains("analysis tables (no trajectory)"));
    for id in ACROSS_RUN {
        assert!(html.contains(&format!("<figure id=\"{id}\">")), "{id} on the page");
    }
    assert!(html.contains("<b>fig2a_colony_orientation</b>: ") && html.contains("has no trajectory.gsd"));
    assert!(!html.contains("failed: "));
}

fn a_malformed_table_is_exit_code_2_naming_file_line_and_column(f: &Fixture) {
    let tmp = tempfile::tempdir().unwrap();
    let cases: [Case; 3] = [
        // a letter in the frame index of the 4th data row (line 5)
        ("tracks.csv", |t| edit_line(t, 5, |l| l.replacen(',', ",x", 1)), &["tracks.csv", "line 5", "column `frame`"]),
        // a missing column
        ("order.csv", |t| t.replacen("g_N", "gN", 1), &["order.csv", "missing required column `g_n`"]),
        // one row of τ̄(t) too few
        ("tau_time.csv", |t| edit_line(t, 3, |_| String::new()), &["tau_time.csv", "frames.csv"]),
    ];
    for (k, (name, edit, says)) in cases.iter().enumerate() {
        let root = tmp.path().join(format!("case{k}"));
        copy_dir(&f.tables, &root);
        let p = root.join("tasks/0001/run/analysis").join(name);
        std::fs::write(&p, edit(&std::fs::read_to_string(&p).unwrap())).unwrap();
        let out = colony(&[
            "figures",
            root.to_str().unwrap(),
            "--panels",
            "fig5e",
            "--out",
            root.join("f").to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        for s in *says {
            assert!(err.contains(s), "{name}: {err:?} should say {s:?}");
        }
        assert!(err.contains("tasks/0001/run/analysis"), "{err}");
        assert!(!root.join("f").exists(), "nothing is written on bad input");
    }
}

/// (table file, how it is spoilt, what the error must say).
type Case = (&'static str, fn(&str) -> String, &'static [&'static str]);

/// `text` with its 1-based line `n` replaced by `f(line)` (an empty result removes it).
fn edit_line(text: &str, n: usize, f: impl Fn(&str) -> String) -> String {
    let mut out = String::new();
    for (i, l) in text.lines().enumerate() {
        let l = if i + 1 == n { f(l) } else { l.to_string() };
        if !l.is_empty() {
            out.push_str(&l);
            out.push('\n');
        }
    }
    out
}

/// Two well-mixed runs (two strains given at random at 100 cells), each analysed with
/// `colony analyze` and `colony analyze strains --spatial --frames -1`, and their tables alone:
/// the range panels gen3, gen4 and gen5 (against the expansion r − R0, whose R0 the trajectory
/// path measures on the frame of the assignment and the table path reads from frames.csv) are
/// byte for byte the same from both.
#[test]
fn range_panels_from_the_tables_are_those_from_the_trajectories() {
    let tmp = tempfile::tempdir().unwrap();
    let (full, tables) = (tmp.path().join("full"), tmp.path().join("tables"));
    let config = tmp.path().join("mixed.toml");
    std::fs::write(
        &config,
        "max_cells = 600\nframe_interval = 0.25\n[assign_strains]\nmode = \"fractions\"\nfractions = [0.5, 0.5]\n\
         at_cells = 100\n[[strains]]\nname = \"A\"\n[[strains]]\nname = \"B\"\n",
    )
    .unwrap();
    for (task, a) in [("0000", "5"), ("0001", "2")] {
        let run = full.join("tasks").join(task).join("run");
        let r = run.to_str().unwrap();
        ok(&["run", "-q", "--config", config.to_str().unwrap(), "--aspect-ratio", a, "--out", r]);
        ok(&["analyze", "-q", r]);
        ok(&["analyze", "strains", "-q", r, "--spatial", "--frames", "-1"]);
        let dst = tables.join("tasks").join(task).join("run");
        std::fs::create_dir_all(dst.join("analysis")).unwrap();
        std::fs::copy(run.join("run.json"), dst.join("run.json")).unwrap();
        for name in ["summary.json", "frames.csv", "order.csv", "strain_heterozygosity.csv", "strain_sectors.csv"] {
            std::fs::copy(run.join("analysis").join(name), dst.join("analysis").join(name)).unwrap();
        }
    }
    // R0 itself, from the frame of the assignment and from frames.csv: the same bits
    for task in ["0000", "0001"] {
        let r0 = |root: &Path| {
            let dir = root.join("tasks").join(task).join("run");
            colony_figures::source::RunSource::open(&dir, None).unwrap().assignment_radius().unwrap()
        };
        let (x, y) = (r0(&full), r0(&tables));
        assert!(x.is_some_and(|r| r > 1.0) && x.map(f64::to_bits) == y.map(f64::to_bits), "R0 {x:?} against {y:?}");
    }
    let out = tempfile::tempdir().unwrap();
    let (a, b) = (out.path().join("from_trajectories"), out.path().join("from_tables"));
    let panels = "gen3,gen4,gen5";
    let said_a = ok(&["figures", full.to_str().unwrap(), "--panels", panels, "--out", a.to_str().unwrap()]);
    let said_b = ok(&["figures", tables.to_str().unwrap(), "--panels", panels, "--out", b.to_str().unwrap()]);
    assert!(!said_a.contains("skipped") && !said_b.contains("skipped"), "{said_a}\n{said_b}");
    for id in ["gen3_sectors_vs_radius", "gen4_heterozygosity_vs_radius", "gen5_heterozygosity_vs_expansion"] {
        for ext in ["svg", "png"] {
            let name = format!("{id}.{ext}");
            let (x, y) = (std::fs::read(a.join(&name)).unwrap(), std::fs::read(b.join(&name)).unwrap());
            assert!(x == y, "{name} differs between the trajectory and the table path");
        }
        let svg = std::fs::read_to_string(a.join(format!("{id}.svg"))).unwrap();
        assert!(!svg.contains("no data") && svg.contains("(1 runs)"), "{id}: a curve per aspect ratio");
    }
}
