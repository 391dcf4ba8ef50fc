//! The local sweep end to end, with a fake `colony` executable: expansion, skip-complete, failure isolation,
//! interruption and resume, stale configs, status and aggregation.

mod sweep_common;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};
use sweep_common::*;

fn done_tasks(root: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(root.join("tasks"))
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .filter(|e| e.path().join("done.json").is_file())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

#[test]
fn plan_prints_the_cartesian_product() {
    let sb = Sandbox::new();
    let m = sb.manifest("p", "[axes]\naspect_ratio = [2.0, 5.0, 10.0]\nseed = [1, 2]\n");
    let o = sb.run(&["plan", m.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    let rows: Vec<Vec<&str>> = out.lines().skip(1).take(6).map(|l| l.split_whitespace().collect()).collect();
    assert_eq!(rows[0], ["0", "2.0", "1", "tasks/0000"]);
    assert_eq!(rows[3], ["3", "5.0", "2", "tasks/0003"]);
    assert_eq!(rows[5], ["5", "10.0", "2", "tasks/0005"]);
    assert!(out.contains("6 tasks"), "{out}");
    assert!(sb.calls().is_empty(), "plan must not run anything");
}

#[test]
fn run_completes_every_task_and_rerun_skips_them() {
    let sb = Sandbox::new();
    let m = sb.manifest("s", AXES_2X2);
    let o = sb.run(&["run", m.to_str().unwrap(), "--jobs", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    let root = sb.path().join("s-out");
    assert_eq!(done_tasks(&root), ["0000", "0001", "0002", "0003"]);
    for t in 0..4 {
        let d = root.join(format!("tasks/{t:04}"));
        for f in [
            "config.toml",
            "log.txt",
            "run/run.json",
            "run/trajectory.gsd",
            "run/lineage.csv",
            "run/analysis/summary.json",
        ] {
            assert!(d.join(f).is_file(), "task {t}: {f} missing");
        }
        assert!(!d.join("lock").exists(), "lock left behind");
    }
    let cfg = std::fs::read_to_string(root.join("tasks/0003/config.toml")).unwrap();
    assert_eq!(cfg, "aspect_ratio = 10.0\nmax_cells = 50\nseed = 2\n");
    assert_eq!(sb.calls().iter().filter(|c| c.starts_with("run ")).count(), 4);
    assert_eq!(sb.calls().iter().filter(|c| c.starts_with("analyze ")).count(), 4);

    sb.clear_calls();
    let again = sb.run(&["run", m.to_str().unwrap(), "--jobs", "2"]);
    assert!(again.status.success(), "{}", text(&again));
    assert!(sb.calls().is_empty(), "re-run ran {:?}", sb.calls());
    assert!(String::from_utf8_lossy(&again.stderr).contains("4 already done"), "{}", text(&again));
}

#[test]
fn a_failing_task_is_reported_with_its_log_and_others_finish() {
    let sb = Sandbox::new();
    let m = sb.manifest("f", AXES_2X2);
    let o = sb.sweep().args(["run", m.to_str().unwrap(), "-j", "1"]).env("FAKE_FAIL_SEED", "2").output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let root = sb.path().join("f-out");
    assert_eq!(done_tasks(&root), ["0000", "0002"]);
    let err = String::from_utf8_lossy(&o.stderr);
    for t in ["0001", "0003"] {
        let log = root.join(format!("tasks/{t}/log.txt"));
        assert!(err.contains(&log.display().to_string()), "log path of {t} not reported:\n{err}");
        assert!(std::fs::read_to_string(&log).unwrap().contains("fake failure for seed 2"));
        assert!(root.join(format!("tasks/{t}/failed.json")).is_file());
    }
    let st = sb.run(&["status", m.to_str().unwrap(), "--no-squeue"]);
    assert_eq!(st.status.code(), Some(1));
    let s = String::from_utf8_lossy(&st.stdout);
    assert!(s.contains("4 tasks: 2 done, 0 running, 2 failed, 0 missing"), "{s}");

    // Fixed: only the failed ones run again, and the failure markers go away.
    sb.clear_calls();
    let o = sb.run(&["run", m.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let runs: Vec<String> = sb.calls().into_iter().filter(|c| c.starts_with("run ")).collect();
    assert_eq!(runs.len(), 2, "{runs:?}");
    assert!(runs.iter().all(|c| c.contains("tasks/0001") || c.contains("tasks/0003")), "{runs:?}");
    assert!(!root.join("tasks/0001/failed.json").exists());
    assert_eq!(sb.run(&["status", m.to_str().unwrap(), "--no-squeue"]).status.code(), Some(0));
}

#[test]
fn exit_zero_without_outputs_is_a_failure_not_done() {
    let sb = Sandbox::new();
    let m = sb.manifest("n", "[axes]\nseed = [1]\n");
    let o = sb.sweep().args(["run", m.to_str().unwrap()]).env("FAKE_NO_LINEAGE", "1").output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("lineage.csv missing"), "{}", text(&o));
    assert!(done_tasks(&sb.path().join("n-out")).is_empty());
}

#[test]
fn changing_the_manifest_reruns_only_tasks_whose_config_changed() {
    let sb = Sandbox::new();
    let m = sb.manifest("c", "[base]\nmax_cells = 50\n[axes]\nseed = [1, 2]\n");
    assert!(sb.run(&["run", m.to_str().unwrap()]).status.success());
    sb.clear_calls();
    // Same axes, new base value: every task's config changes, so every marker is stale.
    std::fs::write(&m, "out = \"c-out\"\n[base]\nmax_cells = 60\n[axes]\nseed = [1, 2]\n").unwrap();
    let st = sb.run(&["status", m.to_str().unwrap(), "--no-squeue"]);
    assert!(String::from_utf8_lossy(&st.stdout).contains("0 done"), "{}", text(&st));
    assert!(sb.run(&["run", m.to_str().unwrap()]).status.success());
    assert_eq!(sb.calls().len(), 2, "{:?}", sb.calls());
    // A third seed: the first two keep their numbers and markers; only the new one runs.
    sb.clear_calls();
    std::fs::write(&m, "out = \"c-out\"\n[base]\nmax_cells = 60\n[axes]\nseed = [1, 2, 3]\n").unwrap();
    assert!(sb.run(&["run", m.to_str().unwrap()]).status.success());
    assert_eq!(sb.calls(), [format!("run {}", sb.path().join("c-out/tasks/0002/config.toml").display())]);
}

#[test]
fn bad_input_is_exit_code_2_with_the_field_named() {
    let sb = Sandbox::new();
    let m = sb.manifest("b", "[axes]\nseed = 3\n");
    let o = sb.run(&["plan", m.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("axes.seed"), "{}", text(&o));
    let m = sb.manifest("b2", "[axes]\nseed = [1]\n");
    let o = sb.run(&["task", m.to_str().unwrap(), "--index", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("out of range"), "{}", text(&o));
}

/// Runs the sweep of `manifest` uninterrupted in a fresh sandbox and returns its aggregate files.
fn reference_aggregate(body: &str) -> std::collections::BTreeMap<String, String> {
    let sb = Sandbox::new();
    let m = sb.manifest("k", body);
    assert!(sb.run(&["run", m.to_str().unwrap(), "-j", "2"]).status.success());
    let o = sb.run(&["aggregate", m.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    tree(&sb.path().join("k-out/aggregate"))
}

/// Whether `pid` is a live (non-zombie) process. An orphaned grandchild that died is a zombie until init
/// reaps it, which can take a moment; that is not a survivor.
fn pid_alive(pid: i32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Ok(stat) => stat.rsplit(')').next().and_then(|r| r.split_whitespace().next()) != Some("Z"),
        Err(_) => false,
    }
}

/// Waits (at most 5 s) for `pid` to be gone; the signal that ends it is already on its way.
fn gone_soon(pid: i32) -> bool {
    let deadline = Instant::now() + Duration::from_secs(5);
    while pid_alive(pid) {
        if Instant::now() > deadline {
            return false;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    true
}

#[test]
fn killed_midway_then_rerun_does_only_unfinished_tasks_and_aggregates_identically() {
    let body = "analyze = true\n[base]\nmax_cells = 50\n[axes]\naspect_ratio = [2.0, 5.0, 10.0]\nseed = [1, 2]\n";
    let sb = Sandbox::new();
    let m = sb.manifest("k", body);
    let root = sb.path().join("k-out");
    let child = sb
        .sweep()
        .args(["run", m.to_str().unwrap(), "-j", "2"])
        .env("FAKE_SLEEP", "0.4")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait (bounded) until some but not all tasks are done, then interrupt.
    let deadline = Instant::now() + Duration::from_secs(30);
    while done_tasks(&root).len() < 2 {
        assert!(Instant::now() < deadline, "sweep made no progress");
        std::thread::sleep(Duration::from_millis(20));
    }
    let sig = std::process::Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(sig.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", text(&out));
    assert!(String::from_utf8_lossy(&out.stderr).contains("INTERRUPTED"), "{}", text(&out));

    let finished = done_tasks(&root);
    assert!(finished.len() >= 2 && finished.len() < 6, "{finished:?}");
    // Every task marked done is complete; nothing holds a lock; no fake colony or its sleep survived.
    for t in &finished {
        assert!(root.join(format!("tasks/{t}/run/analysis/summary.json")).is_file());
    }
    for t in 0..6 {
        assert!(!root.join(format!("tasks/{t:04}/lock")).exists(), "lock left in task {t}");
    }
    for pid in std::fs::read_to_string(&sb.pids).unwrap().split_whitespace() {
        assert!(gone_soon(pid.parse().unwrap()), "process {pid} outlived the sweep");
    }

    // Resume: exactly the unfinished tasks run.
    sb.clear_calls();
    let o = sb.run(&["run", m.to_str().unwrap(), "-j", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    let rerun: Vec<String> = sb.calls().into_iter().filter(|c| c.starts_with("run ")).collect();
    assert_eq!(rerun.len(), 6 - finished.len(), "{rerun:?}");
    for t in &finished {
        assert!(!rerun.iter().any(|c| c.contains(&format!("tasks/{t}/"))), "finished task {t} re-ran");
    }
    let o = sb.run(&["aggregate", m.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let resumed = tree(&root.join("aggregate"));
    assert_eq!(resumed.keys().collect::<Vec<_>>(), ["aggregate.csv", "aggregate.json", "runs.csv"]);
    assert_eq!(resumed, reference_aggregate(body));
}

#[test]
fn aggregate_tables_hold_mean_std_count_per_aspect_ratio() {
    let sb = Sandbox::new();
    let m = sb.manifest("a", AXES_2X2);
    assert!(sb.run(&["run", m.to_str().unwrap()]).status.success());
    let o = sb.run(&["aggregate", m.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let t = colony_sweep::AggregateTable::load(&sb.path().join("a-out/aggregate/aggregate.json")).unwrap();
    assert_eq!(t.group_by, ["aspect_ratio"]);
    assert_eq!(t.measures, ["H0", "defects.minus", "defects.plus", "tau_bar"]);
    // Fake summary: tau_bar = ar * seed over seeds {1, 2}: mean 1.5 ar, sample std ar / sqrt(2).
    for (g, ar) in t.groups.iter().zip([2.0, 10.0]) {
        let s = &g.stats["tau_bar"];
        assert_eq!(s.count, 2);
        assert!((s.mean - 1.5 * ar).abs() < 1e-12);
        assert!((s.std.unwrap() - ar / 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(g.stats["defects.plus"].mean, 1.5);
    }
    let csv = std::fs::read_to_string(sb.path().join("a-out/aggregate/aggregate.csv")).unwrap();
    assert!(csv.starts_with("aspect_ratio,n_runs,H0.mean,H0.std,H0.count,"), "{csv}");
    assert_eq!(csv.lines().count(), 3);
    let runs = std::fs::read_to_string(sb.path().join("a-out/aggregate/runs.csv")).unwrap();
    assert_eq!(runs.lines().next().unwrap(), "index,aspect_ratio,seed,H0,defects.minus,defects.plus,tau_bar");
    assert!(runs.lines().nth(4).unwrap().starts_with("3,10.0,2,"), "{runs}");
}

#[test]
fn aggregate_runs_missing_analyses_and_leaves_out_unfinished_tasks() {
    let sb = Sandbox::new();
    // No analysis during the run; seed 2 fails.
    let m = sb.manifest("g", "[axes]\naspect_ratio = [2.0]\nseed = [1, 2, 3]\n");
    let o = sb.sweep().args(["run", m.to_str().unwrap()]).env("FAKE_FAIL_SEED", "2").output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(!sb.calls().iter().any(|c| c.starts_with("analyze")));
    sb.clear_calls();
    let o = sb.run(&["aggregate", m.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(sb.calls().iter().filter(|c| c.starts_with("analyze")).count(), 2);
    let t = colony_sweep::AggregateTable::load(&sb.path().join("g-out/aggregate/aggregate.json")).unwrap();
    assert_eq!((t.n_runs, t.missing_tasks.clone()), (2, vec![1]));
    assert_eq!(t.groups[0].stats["tau_bar"].mean, 4.0); // (2*1 + 2*3) / 2
}

#[test]
fn presets_plan_with_the_documented_sizes() {
    let sb = Sandbox::new();
    let o = sb.run(&["plan", "--preset", "paper"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("110 tasks"));
    let o = sb.run(&["plan", "--preset", "quick", "--out", "q", "--write", "q.toml"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("6 tasks"));
    let m = colony_sweep::Manifest::load(&sb.path().join("q.toml"), None).unwrap();
    assert_eq!(m.base["max_cells"].as_integer(), Some(400));
    assert_eq!(m.root, sb.path().canonicalize().unwrap().join("q"));
    for (preset, tasks) in [
        ("genetics", "180 tasks"),
        ("range", "90 tasks"),
        ("range-mixed", "90 tasks"),
        ("range-mixed-thin", "90 tasks"),
    ] {
        let o = sb.run(&["plan", "--preset", preset]);
        assert!(o.status.success(), "{}", text(&o));
        assert!(String::from_utf8_lossy(&o.stdout).contains(tasks), "{preset}");
    }
}

/// Every task of every preset is a config `colony run` accepts (its [base] with the task's axis values).
#[test]
fn every_preset_task_is_a_valid_run_config() {
    use colony_sweep::{plan, Manifest, Preset};
    for p in Preset::ALL {
        let m = Manifest::preset(p, Some(std::path::Path::new("/tmp/x"))).unwrap();
        for task in plan::expand(&m).unwrap() {
            let text = task.config_text();
            let params = colony_sim::params::Params::from_toml_str(&text)
                .unwrap_or_else(|e| panic!("{} task {}: {e}\n{text}", p.name(), task.index));
            params.validate().unwrap_or_else(|e| panic!("{} task {}: {e}", p.name(), task.index));
        }
    }
}

#[test]
fn scancel_style_sigterm_to_every_process_is_an_interruption_not_a_failure() {
    // scancel signals all processes of the job: the colony child may die before the sweep sees its signal.
    let sb = Sandbox::new();
    let m = sb.manifest("x", "[axes]\nseed = [1]\n");
    let child = sb
        .sweep()
        .args(["task", m.to_str().unwrap(), "--index", "0"])
        .env("FAKE_SLEEP", "20")
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(20);
    let pids = loop {
        let p = std::fs::read_to_string(&sb.pids).unwrap_or_default();
        if p.split_whitespace().count() >= 2 {
            break p;
        }
        assert!(Instant::now() < deadline, "fake colony never started");
        std::thread::sleep(Duration::from_millis(10));
    };
    for pid in pids.split_whitespace() {
        std::process::Command::new("kill").args(["-TERM", pid]).status().unwrap();
    }
    std::thread::sleep(Duration::from_millis(50));
    std::process::Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(143), "{}", text(&out));
    let dir = sb.path().join("x-out/tasks/0000");
    for f in ["done.json", "failed.json", "lock"] {
        assert!(!dir.join(f).exists(), "{f} written by an interrupted task");
    }
}

#[test]
fn parallel_colonies_share_the_cores_through_rayon_num_threads() {
    let sb = Sandbox::new();
    let m = sb.manifest("r", "[axes]\nseed = [1, 2]\n");
    let env = sb.path().join("env.txt");
    let seen = |o: &std::process::Output| {
        assert!(o.status.success(), "{}", text(o));
        let v: Vec<String> = std::fs::read_to_string(&env).unwrap().lines().map(str::to_string).collect();
        std::fs::remove_file(&env).unwrap();
        v
    };
    let cores = std::thread::available_parallelism().unwrap().get();
    let o = sb
        .sweep()
        .args(["run", m.to_str().unwrap(), "-j", "2"])
        .env("FAKE_ENV", &env)
        .env_remove("RAYON_NUM_THREADS")
        .output()
        .unwrap();
    let want = format!("RAYON_NUM_THREADS={}", (cores / 2).max(1));
    assert_eq!(seen(&o), [want.clone(), want]);
    // An explicit setting wins; a SLURM array task uses its allocation.
    std::fs::remove_dir_all(sb.path().join("r-out")).unwrap();
    let o = sb
        .sweep()
        .args(["run", m.to_str().unwrap(), "-j", "1"])
        .env("FAKE_ENV", &env)
        .env("RAYON_NUM_THREADS", "7")
        .output()
        .unwrap();
    assert_eq!(seen(&o), ["RAYON_NUM_THREADS=7"; 2]);
    std::fs::remove_dir_all(sb.path().join("r-out")).unwrap();
    let o = sb
        .sweep()
        .args(["task", m.to_str().unwrap(), "--index", "1"])
        .env("FAKE_ENV", &env)
        .env_remove("RAYON_NUM_THREADS")
        .env("SLURM_CPUS_PER_TASK", "3")
        .output()
        .unwrap();
    assert_eq!(seen(&o), ["RAYON_NUM_THREADS=3"]);
}

#[test]
fn a_colony_run_still_writing_a_task_is_orphaned_in_status_and_skipped_not_collided_with() {
    // stands in for a `colony run` that outlived its sweep: this process holds task 1's run-directory lock
    let sb = Sandbox::new();
    let m = sb.manifest("o", AXES_2X2);
    let root = sb.path().join("o-out");
    let run1 = root.join("tasks/0001/run");
    std::fs::create_dir_all(&run1).unwrap();
    let held = colony_format::RunLock::acquire(&run1).unwrap();
    let me = std::process::id();

    let o = sb.run(&["status", m.to_str().unwrap(), "--no-squeue"]);
    let out = text(&o);
    assert!(out.contains("0 running") && out.contains("1 orphaned"), "{out}");
    assert!(out.contains(&format!("orphaned task 1: colony run pid {me}")), "{out}");

    let o = sb.run(&["run", m.to_str().unwrap(), "-j", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains(&format!("task 1: skipped: already running (pid {me}")), "{}", text(&o));
    assert_eq!(done_tasks(&root), ["0000", "0002", "0003"]);
    assert!(!sb.calls().iter().any(|c| c.contains("tasks/0001/")), "task 1 was started beside its writer");
    assert!(!root.join("tasks/0001/failed.json").exists());

    drop(held); // the writer ends: the next run does the task
    let o = sb.run(&["run", m.to_str().unwrap(), "-j", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(done_tasks(&root), ["0000", "0001", "0002", "0003"]);
    let o = sb.run(&["status", m.to_str().unwrap(), "--no-squeue"]);
    assert!(text(&o).contains("4 done") && !text(&o).contains("orphaned"), "{}", text(&o));
}
