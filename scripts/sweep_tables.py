"""What the study collectors share (scripts/genetics-collect.py, scripts/range-mixed-collect.py,
scripts/huygens-table.py): copying a finished sweep task's small files — the ones `colony figures` redraws the
across-run panels from — into the repository, listing every colony collected there, the mean ± standard error of their tables, and the Wilson score
interval of a share. Tested in scripts/tests/test_sweep_tables.py."""
import math
import os
import shutil

SMALL = ["summary.json", "frames.csv", "order.csv", "strains.csv"]


def copy_small(task, out):
    """config.toml, done.json, run/run.json and run/analysis/{SMALL} of sweep task directory `task` into `out`."""
    os.makedirs(os.path.join(out, "run", "analysis"), exist_ok=True)
    for f in ["config.toml", "done.json"]:
        shutil.copyfile(os.path.join(task, f), os.path.join(out, f))
    shutil.copyfile(os.path.join(task, "run", "run.json"), os.path.join(out, "run", "run.json"))
    for f in SMALL:
        shutil.copyfile(os.path.join(task, "run", "analysis", f), os.path.join(out, "run", "analysis", f))


def collect_finished(src, dest, each=None):
    """Copies every finished task (its done.json) of sweep output `src` into `dest`/tasks/NNNN with copy_small, then
    calls each(task, out) on it when given (a collector's own measurements of the trajectory)."""
    for name in sorted(os.listdir(os.path.join(src, "tasks"))):
        task = os.path.join(src, "tasks", name)
        if os.path.isfile(os.path.join(task, "done.json")):
            out = os.path.join(dest, "tasks", name)
            copy_small(task, out)
            if each:
                each(task, out)


def collected(dest):
    """(name, directory) of every colony collected into `dest`, from any sweep output (any machine), by name."""
    tasks = os.path.join(dest, "tasks")
    for name in sorted(os.listdir(tasks)):
        if os.path.isfile(os.path.join(tasks, name, "done.json")):
            yield name, os.path.join(tasks, name)


def mean_se(x):
    """Mean and standard error of the mean of the numbers x (the error nan for fewer than two)."""
    m = sum(x) / len(x)
    se = math.sqrt(sum((y - m) ** 2 for y in x) / (len(x) - 1) / len(x)) if len(x) > 1 else float("nan")
    return m, se


def wilson(k, n, z=1.96):
    """The Wilson score interval (lo, hi) of the share k/n at the normal quantile z (1.96: 95 %)."""
    c = (k + z * z / 2) / (n + z * z)
    h = z * math.sqrt(k * (n - k) / n + z * z / 4) / (n + z * z)
    return c - h, c + h
