//! Cross-check of defect linking against trackpy (`trackpy.link`) on synthetic
//! moving points. Needs the project's test Python with trackpy:
//! `scripts/setup-python.sh trackpy` (interpreter from COLONY_TEST_PYTHON,
//! default `.venv-test/bin/python` at the workspace root).
mod fields_common;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use colony_analysis::tracking::{link, LinkParams};
use fields_common::Rng;

fn python() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let py =
        std::env::var_os("COLONY_TEST_PYTHON").map(PathBuf::from).unwrap_or_else(|| root.join(".venv-test/bin/python"));
    assert!(
        py.exists(),
        "Python interpreter {} not found: run scripts/setup-python.sh trackpy (or set COLONY_TEST_PYTHON)",
        py.display()
    );
    py
}

const SCRIPT: &str = r#"
import sys, pandas as pd, trackpy as tp
tp.quiet()
df = pd.read_csv(sys.argv[1])
out = tp.link(df, search_range=float(sys.argv[2]), memory=int(sys.argv[3]))
out = out.sort_values("row")
for r, p in zip(out["row"], out["particle"]):
    print(int(r), int(p))
"#;

#[test]
fn linking_matches_trackpy() {
    // 40 drifting random walkers in a 30 × 30 box over 25 frames; each point is
    // missing from a frame with probability 0.08 (gaps of 1–3 frames occur),
    // and 10 walkers are born late.
    let mut rng = Rng(2024);
    let (nw, nf) = (40, 25);
    let mut pos: Vec<[f64; 2]> = (0..nw).map(|_| [30.0 * rng.uniform(), 30.0 * rng.uniform()]).collect();
    let vel: Vec<[f64; 2]> = (0..nw).map(|_| [0.1 * rng.normal(), 0.1 * rng.normal()]).collect();
    let birth: Vec<usize> = (0..nw).map(|w| if w < 30 { 0 } else { (rng.uniform() * nf as f64) as usize }).collect();
    let mut frames: Vec<Vec<[f64; 2]>> = Vec::new();
    for f in 0..nf {
        let mut pts = Vec::new();
        for w in 0..nw {
            pos[w][0] += vel[w][0] + 0.05 * rng.normal();
            pos[w][1] += vel[w][1] + 0.05 * rng.normal();
            if f >= birth[w] && rng.uniform() > 0.08 {
                pts.push(pos[w]);
            }
        }
        frames.push(pts);
    }
    let params = LinkParams { max_displacement: 1.0, memory: 2, ..Default::default() };
    let ours = link(&frames, &params);
    // Table for trackpy: one row per observation.
    let dir = std::env::temp_dir().join(format!("colony-trackpy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("points.csv");
    let mut text = String::from("row,frame,x,y\n");
    let mut rows: Vec<(usize, usize)> = Vec::new();
    for (f, pts) in frames.iter().enumerate() {
        for (k, p) in pts.iter().enumerate() {
            text.push_str(&format!("{},{},{},{}\n", rows.len(), f, p[0], p[1]));
            rows.push((f, k));
        }
    }
    std::fs::write(&csv, text).unwrap();
    let script = dir.join("link.py");
    std::fs::write(&script, SCRIPT).unwrap();
    let out = std::process::Command::new(python())
        .arg(&script)
        .arg(&csv)
        .arg(params.max_displacement.to_string())
        .arg(params.memory.to_string())
        .output()
        .expect("run python");
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        out.status.success(),
        "trackpy failed (run scripts/setup-python.sh trackpy): {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let theirs: Vec<usize> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(theirs.len(), rows.len());
    partition_matches(&ours, &frames, &rows, &theirs).unwrap();
    // Non-trivial: gaps were bridged by memory, and some subnetwork conflict
    // occurred where greedy nearest-neighbour linking would differ from trackpy.
    assert!(ours.iter().any(|t| t.points.windows(2).any(|w| w[1].frame - w[0].frame == 3)));
    assert_eq!(ours.len(), map_len(&theirs));
    let greedy = link(&frames, &LinkParams { max_subnet: 0, ..params });
    assert!(partition_matches(&greedy, &frames, &rows, &theirs).is_err(), "no linking conflict in the data");
}

fn map_len(ids: &[usize]) -> usize {
    ids.iter().collect::<std::collections::HashSet<_>>().len()
}

/// Same partition of observations into trajectories (ids may differ): a bijection between ids.
fn partition_matches(
    ours: &[colony_analysis::tracking::Track],
    frames: &[Vec<[f64; 2]>],
    rows: &[(usize, usize)],
    theirs: &[usize],
) -> Result<(), String> {
    let mut our_id: HashMap<(usize, usize), usize> = HashMap::new();
    for t in ours {
        for p in &t.points {
            our_id.insert((p.frame, p.index), t.id);
        }
    }
    let mut map: HashMap<usize, usize> = HashMap::new();
    let mut back: HashMap<usize, usize> = HashMap::new();
    for (r, key) in rows.iter().enumerate() {
        let a = our_id[key];
        if *map.entry(a).or_insert(theirs[r]) != theirs[r] || *back.entry(theirs[r]).or_insert(a) != a {
            return Err(format!(
                "row {r} (frame {}, {:?}): our track {a} vs trackpy particle {}",
                key.0, frames[key.0][key.1], theirs[r]
            ));
        }
    }
    Ok(())
}
