//! The SLURM path without a cluster: generated scripts (contents, and executed as array tasks would be),
//! submission through a stand-in `sbatch`, and `status` reading a stand-in `squeue`.
//! scripts/ci-sweep.sh runs the same sweep through a real SLURM controller.

mod sweep_common;
use std::path::Path;
use sweep_common::*;

const SLURM_2X2: &str = "analyze = true\n[base]\nmax_cells = 50\n[axes]\naspect_ratio = [2.0, 10.0]\nseed = [1, 2]\n\
    [slurm]\npartition = \"debug\"\ntime = \"00:10:00\"\nmem = \"1G\"\ncpus_per_task = 1\nthrottle = 2\n\
    extra = [\"--account=lab\"]\n";

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn array_script_has_the_array_resources_and_the_task_command() {
    let sb = Sandbox::new();
    let m = sb.manifest("s", SLURM_2X2);
    let o = sb.run(&["slurm", m.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let root = sb.path().canonicalize().unwrap().join("s-out");
    let array = read(&root.join("slurm/array.sbatch"));
    let lines: Vec<&str> = array.lines().collect();
    assert_eq!(lines[0], "#!/bin/bash");
    for want in [
        "#SBATCH --job-name=colony-s",
        "#SBATCH --array=0-3%2",
        "#SBATCH --partition=debug",
        "#SBATCH --time=00:10:00",
        "#SBATCH --mem=1G",
        "#SBATCH --cpus-per-task=1",
        "#SBATCH --account=lab",
        &format!("#SBATCH --output={}/slurm/logs/task-%A_%a.out", root.display()),
    ] {
        assert!(lines.contains(&want), "missing {want:?} in\n{array}");
    }
    let exec = lines.iter().find(|l| l.starts_with("exec ")).expect("exec line");
    assert!(exec.contains("--colony-exe"), "{exec}");
    assert!(
        exec.ends_with(&format!(" task {}/manifest.toml --index \"$SLURM_ARRAY_TASK_ID\"", root.display())),
        "{exec}"
    );
    // #SBATCH lines must all come before the first command, or sbatch ignores them.
    let first_cmd = lines.iter().position(|l| !l.starts_with('#')).unwrap();
    assert!(lines[first_cmd..].iter().all(|l| !l.starts_with("#SBATCH")));

    let agg = read(&root.join("slurm/aggregate.sbatch"));
    assert!(agg.contains("#SBATCH --job-name=colony-s-aggregate"), "{agg}");
    assert!(agg.lines().any(|l| l.starts_with("exec ") && l.contains(" aggregate ")), "{agg}");
    assert!(!agg.contains("--array"));
    let submit = read(&root.join("slurm/submit.sh"));
    assert!(submit.contains("--dependency=afterok:\"$jid\""), "{submit}");
    // The frozen manifest is what the array tasks read.
    let frozen = colony_sweep::Manifest::load(&root.join("manifest.toml"), None).unwrap();
    assert_eq!(frozen, colony_sweep::Manifest::load(&m, None).unwrap());
}

#[test]
fn without_throttle_the_array_has_no_percent() {
    let sb = Sandbox::new();
    let m = sb.manifest("t", "[axes]\nseed = [1, 2, 3]\n");
    assert!(sb.run(&["slurm", m.to_str().unwrap(), "--no-aggregate"]).status.success());
    let array = read(&sb.path().join("t-out/slurm/array.sbatch"));
    assert!(array.lines().any(|l| l == "#SBATCH --array=0-2"), "{array}");
    assert!(!sb.path().join("t-out/slurm/aggregate.sbatch").exists());
}

#[test]
fn array_tasks_executed_by_index_reproduce_the_local_sweep() {
    let sb = Sandbox::new();
    let local = sb.manifest("local", SLURM_2X2);
    let viaslurm = sb.manifest("arr", SLURM_2X2);
    assert!(sb.run(&["run", local.to_str().unwrap(), "-j", "2"]).status.success());
    assert!(sb.run(&["slurm", viaslurm.to_str().unwrap()]).status.success());
    let script = sb.path().join("arr-out/slurm/array.sbatch");
    // What each array task does: run the script with its SLURM_ARRAY_TASK_ID (out of order on purpose).
    for i in [3, 0, 2, 1] {
        let o = std::process::Command::new("bash")
            .arg(&script)
            .env("SLURM_ARRAY_TASK_ID", i.to_string())
            .env("FAKE_CALLS", &sb.calls)
            .output()
            .unwrap();
        assert!(o.status.success(), "array task {i}: {}", text(&o));
    }
    for t in 0..4 {
        for f in ["run/trajectory.gsd", "run/lineage.csv", "run/analysis/summary.json", "config.toml"] {
            let a = std::fs::read(sb.path().join(format!("local-out/tasks/{t:04}/{f}"))).unwrap();
            let b = std::fs::read(sb.path().join(format!("arr-out/tasks/{t:04}/{f}"))).unwrap();
            assert_eq!(a, b, "task {t} {f} differs");
        }
    }
    // The aggregation job's script, run after the array, aggregates the same numbers as locally.
    let o = std::process::Command::new("bash").arg(sb.path().join("arr-out/slurm/aggregate.sbatch")).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert!(sb.run(&["aggregate", local.to_str().unwrap()]).status.success());
    for f in ["aggregate.csv", "runs.csv"] {
        assert_eq!(
            read(&sb.path().join("local-out/aggregate").join(f)),
            read(&sb.path().join("arr-out/aggregate").join(f))
        );
    }
    let load =
        |d: &str| colony_sweep::AggregateTable::load(&sb.path().join(d).join("aggregate/aggregate.json")).unwrap();
    let (a, b) = (load("local-out"), load("arr-out"));
    assert_eq!((a.sweep.as_str(), b.sweep.as_str()), ("local", "arr"));
    assert_eq!(a.groups, b.groups);
    // A resubmitted array task of a finished task does nothing.
    sb.clear_calls();
    let o = std::process::Command::new("bash")
        .arg(&script)
        .env("SLURM_ARRAY_TASK_ID", "2")
        .env("FAKE_CALLS", &sb.calls)
        .output()
        .unwrap();
    assert!(o.status.success() && sb.calls().is_empty(), "{}", text(&o));
}

/// A directory with stand-in `sbatch` (records its arguments, answers like `--parsable`) and `squeue`.
fn fake_slurm_bin(sb: &Sandbox) -> std::path::PathBuf {
    let bin = sb.path().join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let log = sb.path().join("sbatch-args.txt");
    write_exec(
        &bin.join("sbatch"),
        &format!(
            "#!/bin/bash\necho \"$*\" >> '{}'\nn=$(wc -l < '{}')\nif [ \"$n\" = 1 ]; then echo '4242;colony'; else echo 4243; fi\n",
            log.display(),
            log.display()
        ),
    );
    write_exec(
        &bin.join("squeue"),
        "#!/bin/bash\n# -r -j 4242 -o '%K %T': two tasks still queued; -j 4243: the aggregation job pends.\n\
         case \"$*\" in *-r*4242*) printf '2 RUNNING\\n3 PENDING\\n' ;; *4243*) echo PENDING ;; *) echo 'slurm_load_jobs error: Invalid job id specified' >&2; exit 1 ;; esac\n",
    );
    bin
}

#[test]
fn submit_chains_aggregation_after_the_array_and_status_reads_squeue() {
    let sb = Sandbox::new();
    let m = sb.manifest("q", SLURM_2X2);
    let bin = fake_slurm_bin(&sb);
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let o = sb.sweep().args(["slurm", m.to_str().unwrap(), "--submit"]).env("PATH", &path).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("submitted array job 4242 (4 tasks)"), "{out}");
    assert!(out.contains("submitted aggregation job 4243 (afterok:4242)"), "{out}");
    let args = read(&sb.path().join("sbatch-args.txt"));
    let calls: Vec<&str> = args.lines().collect();
    assert_eq!(calls.len(), 2);
    assert!(calls[0].starts_with("--parsable ") && calls[0].ends_with("slurm/array.sbatch"), "{}", calls[0]);
    assert!(
        calls[1].contains("--dependency=afterok:4242") && calls[1].contains("--kill-on-invalid-dep=yes"),
        "{}",
        calls[1]
    );
    assert!(calls[1].ends_with("slurm/aggregate.sbatch"), "{}", calls[1]);
    let jobs: serde_json::Value = serde_json::from_str(&read(&sb.path().join("q-out/slurm/jobs.json"))).unwrap();
    assert_eq!(jobs[0]["array_job"], "4242");

    // Two tasks done locally, two in the queue.
    for i in ["0", "1"] {
        assert!(sb.run(&["task", m.to_str().unwrap(), "--index", i]).status.success());
    }
    let st = sb.sweep().args(["status", m.to_str().unwrap()]).env("PATH", &path).output().unwrap();
    assert_eq!(st.status.code(), Some(1));
    let s = String::from_utf8_lossy(&st.stdout);
    assert!(s.contains("4 tasks: 2 done, 0 running, 0 failed, 2 missing"), "{s}");
    assert!(s.contains("squeue   PENDING: tasks 3") && s.contains("squeue   RUNNING: tasks 2"), "{s}");
    assert!(s.contains("aggregation job 4243: PENDING"), "{s}");
    let js = sb.sweep().args(["status", m.to_str().unwrap(), "--json"]).env("PATH", &path).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&js.stdout).unwrap();
    assert_eq!(v["done"], serde_json::json!([0, 1]));
    assert_eq!(v["queue"]["3"], "PENDING");
}

#[test]
fn sbatch_refusal_is_an_error_with_its_message() {
    let sb = Sandbox::new();
    let m = sb.manifest("r", SLURM_2X2);
    let bin = sb.path().join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    write_exec(
        &bin.join("sbatch"),
        "#!/bin/bash\necho 'sbatch: error: invalid partition specified: debug' >&2\nexit 1\n",
    );
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let o = sb.sweep().args(["slurm", m.to_str().unwrap(), "--submit"]).env("PATH", &path).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("invalid partition specified"), "{}", text(&o));
}
