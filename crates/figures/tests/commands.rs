//! Each command on small synthetic runs: files exist, decode, and have the expected size.

#[allow(dead_code)]
mod common;
use colony_figures::movie::MovieColor;
use colony_figures::panels::PANELS;
use colony_figures::{
    make_figures, make_movie, make_report, parse_zoom, FiguresError, FiguresOptions, MovieOptions, ReportOptions,
};
use std::path::{Path, PathBuf};

/// `colony figures DIRS...` with its defaults (PNG + SVG, every panel).
fn figures(dirs: &[&Path]) -> FiguresOptions {
    FiguresOptions { dirs: dirs.iter().map(|d| d.to_path_buf()).collect(), svg: true, ..Default::default() }
}

/// `colony figures` as the binary reports it: 0, or 1 when a panel failed.
fn figures_code(o: &FiguresOptions) -> Result<u8, FiguresError> {
    make_figures(o).map(|r| u8::from(r.failed() > 0))
}

/// `colony movie DIR` with its defaults.
fn movie(dir: &Path) -> MovieOptions {
    MovieOptions {
        dir: dir.to_path_buf(),
        color: MovieColor::Orientation,
        out: None,
        frames: 120,
        size: 640,
        fps: 15.0,
    }
}

fn check_png(path: &Path, w: u32, h: u32) {
    let (pw, ph, ppm) = common::png_info(path);
    assert_eq!((pw, ph), (w, h), "{}", path.display());
    // 200 dpi = 7874 pixels per metre
    assert_eq!(ppm, Some(7874), "{}", path.display());
}

fn check_svg(path: &Path) {
    let s = std::fs::read_to_string(path).unwrap();
    assert!(s.starts_with("<?xml") || s.starts_with("<svg"), "{}", path.display());
    assert!(s.trim_end().ends_with("</svg>"), "{}", path.display());
    assert!(s.len() > 2000, "{} is only {} bytes", path.display(), s.len());
}

#[test]
fn figures_of_one_run_and_of_several() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("ar4"), tmp.path().join("ar5"));
    common::write_run(&a, 4.0);
    common::write_run(&b, 5.0);

    // one run: every single-run panel, PNG + SVG
    let out = tmp.path().join("one");
    assert_eq!(figures_code(&FiguresOptions { out: Some(out.clone()), ..figures(&[&a]) }).unwrap(), 0);
    for p in PANELS {
        let png = out.join(format!("{}.png", p.id));
        // the nutrient panels need a run with a nutrient field (tests/nutrient.rs): skipped here
        let drawn = !p.multi_run && !p.id.starts_with("nut");
        assert_eq!(png.exists(), drawn, "{}", p.id);
        if !drawn {
            continue;
        }
        // colony/field maps are 5.4 × 4.6 in, plots 5.0 × 3.8 in, at 200 dpi
        let is_map = ["fig2", "fig3a", "fig3b", "fig3c", "fig3d", "fig3e", "fig3g", "fig3h", "fig5b", "fig6a"]
            .iter()
            .any(|s| p.id.starts_with(s));
        if is_map {
            check_png(&png, 1080, 920);
        } else {
            check_png(&png, 1000, 760);
        }
        check_svg(&out.join(format!("{}.svg", p.id)));
    }

    // two runs: the aspect-ratio panels too, PNG only
    let out2 = tmp.path().join("two");
    let o = FiguresOptions {
        out: Some(out2.clone()),
        panels: Some("fig5,fig6,fig3f".into()),
        svg: false,
        ..figures(&[&a, &b])
    };
    assert_eq!(figures_code(&o).unwrap(), 0);
    for id in [
        "fig3f_orientational_order",
        "fig5b_tau_map",
        "fig5c_tau_map",
        "fig5d_tau_time",
        "fig5e_tau_vs_aspect_ratio",
        "fig6a_alleles",
        "fig6b_alleles",
        "fig6c_h0_vs_aspect_ratio",
    ] {
        assert!(out2.join(format!("{id}.png")).exists(), "{id}");
        assert!(!out2.join(format!("{id}.svg")).exists(), "{id}");
    }
    assert!(!out2.join("fig2a_colony_orientation.png").exists());
}

#[test]
fn report_is_one_self_contained_page() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    common::write_run(&run, 5.0);
    let rep =
        make_report(&ReportOptions { dirs: vec![run.clone()], out: None, panels: Some("fig2a,fig4e,fig6a".into()) })
            .unwrap();
    assert_eq!(rep.failed_panels, 0);
    assert_eq!(rep.index, run.join("report/index.html"));
    let html = std::fs::read_to_string(run.join("report/index.html")).unwrap();
    assert_eq!(html.matches("<img").count(), 3);
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), 3);
    // links are relative (open from the file system), parameters from run.json are shown
    assert!(html.contains("href=\"fig2a_colony_orientation.svg\""));
    assert!(html.contains("params.aspect_ratio"));
    assert!(html.contains("H₀"));
    check_png(&run.join("report/fig4e_defect_msd.png"), 1000, 760);
}

#[test]
fn movie_gif_has_one_frame_per_sampled_frame() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    common::write_run(&run, 5.0);
    for (color, frames) in [(MovieColor::Orientation, 20), (MovieColor::Allele, 5), (MovieColor::Tau, 3)] {
        let out = tmp.path().join(format!("{}.gif", color.name()));
        let rep =
            make_movie(&MovieOptions { color, out: Some(out.clone()), frames, size: 160, ..movie(&run) }).unwrap();
        assert_eq!(rep.path, out);
        let mut opts = gif::DecodeOptions::new();
        opts.set_color_output(gif::ColorOutput::RGBA);
        let mut dec = opts.read_info(std::fs::File::open(&out).unwrap()).unwrap();
        assert_eq!((dec.width(), dec.height()), (160, 160));
        let mut n = 0;
        while dec.read_next_frame().unwrap().is_some() {
            n += 1;
        }
        let want = frames.min(common::FRAMES as usize);
        assert_eq!(n, want, "{color:?}");
    }
}

#[test]
fn bad_input_is_exit_code_2_with_the_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("nope");
    let e = make_figures(&figures(&[&missing])).unwrap_err();
    assert!(e.is_bad_input());
    assert!(e.to_string().contains("nope"), "{e}");

    // a directory that is neither a run nor a sweep
    let e = make_figures(&figures(&[tmp.path()])).unwrap_err();
    assert!(matches!(e, FiguresError::Usage(_)) && e.to_string().contains("trajectory.gsd"), "{e}");

    let run = tmp.path().join("run");
    common::write_run(&run, 5.0);
    let e = parse_zoom("1,0,0,1").unwrap_err();
    assert!(e.is_bad_input() && e.to_string().contains("X0 < X1"), "{e}");
    for bad in [
        FiguresOptions { panels: Some("fig9".into()), ..figures(&[&run]) },
        FiguresOptions { frame: Some(99), ..figures(&[&run]) },
    ] {
        let e = make_figures(&bad).unwrap_err();
        assert!(e.is_bad_input(), "{bad:?}: {e}");
    }
    // a corrupt trajectory is bad input too
    std::fs::write(run.join("trajectory.gsd"), b"not a gsd file").unwrap();
    assert!(make_figures(&figures(&[&run])).unwrap_err().is_bad_input());
    // a movie must be .gif or .mp4
    common::write_run(&tmp.path().join("run2"), 5.0);
    let o = MovieOptions { out: Some(PathBuf::from("x.avi")), ..movie(&tmp.path().join("run2")) };
    assert!(make_movie(&o).unwrap_err().is_bad_input());
}

#[test]
fn a_sweep_root_is_read_through_its_tasks() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("sweep");
    common::write_run(&root.join("tasks/0000/run"), 4.0);
    common::write_run(&root.join("tasks/0001/run"), 5.0);
    std::fs::create_dir_all(root.join("tasks/0002")).unwrap(); // unfinished task: no run yet
    let o = FiguresOptions { panels: Some("fig6c,fig5e".into()), svg: false, ..figures(&[&root]) };
    assert_eq!(figures_code(&o).unwrap(), 0);
    for id in ["fig5e_tau_vs_aspect_ratio", "fig6c_h0_vs_aspect_ratio"] {
        check_png(&root.join(format!("figures/{id}.png")), 1000, 760);
    }
}
