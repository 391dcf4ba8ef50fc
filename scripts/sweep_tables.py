"""What the study collectors share (scripts/genetics-collect.py, scripts/range-mixed-collect.py,
scripts/huygens-table.py): copying a finished sweep task's small files — the ones `colony figures` redraws the
across-run panels from — into the repository, listing every colony collected there, the mean ± standard error of
their tables, the Wilson score interval of a share, Fisher's exact test of two shares and whether a mutant is at
the front as its colony expands. Tested in
scripts/tests/test_sweep_tables.py."""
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


def fisher_exact(k1, n1, k2, n2):
    """Two-sided p of Fisher's exact test that k1 of n1 and k2 of n2 are draws of one share: the hypergeometric
    probability, given both margins, of every table at most as likely as the observed one (Fisher 1935; the
    convention of scipy.stats.fisher_exact, ties within a relative 1e-7)."""
    total, hits = n1 + n2, k1 + k2
    lo, hi = max(0, hits - n2), min(n1, hits)

    def prob(x):
        return math.comb(n1, x) * math.comb(n2, hits - x) / math.comb(total, hits)

    observed = prob(k1)
    return min(1.0, sum(q for q in map(prob, range(lo, hi + 1)) if q <= observed * (1 + 1e-7)))


def _since_assignment(front, n0):
    """The rows of strain_front.csv from the first frame with at least n0 cells (the strains' assignment) on, and R0,
    the edge radius there."""
    grown = [r for r in front if int(r["n_cells"]) >= n0]
    return grown, float(grown[0]["edge_radius"])


def at_front_by_expansion(front, strain, n0, ratios):
    """Whether `strain` has rods at the front (strain_front.csv's front_<strain>, docs/ANALYSIS.md "Strains at the
    front") at the first frame whose edge radius reaches q·R0, for each q of `ratios`; R0 is the edge radius at the
    first frame with at least n0 cells (the strains' assignment). `front`: the rows of strain_front.csv as dicts.
    Returns R0 and one entry per ratio: True, False, or None where the colony never reaches q·R0."""
    grown, r0 = _since_assignment(front, n0)
    out = []
    for q in ratios:
        hit = next((r for r in grown if float(r["edge_radius"]) >= q * r0), None)
        out.append(None if hit is None else int(hit[f"front_{strain}"]) > 0)
    return r0, out


def last_at_front(front, strain, n0):
    """The edge radius, in units of R0 (as `at_front_by_expansion`), of the last frame at or after the assignment where
    `strain` has rods at the front, and of the colony's last frame: where a lost strain was last seen at the front, and
    how far the colony grew after that. The first is None where the strain is never at the front."""
    grown, r0 = _since_assignment(front, n0)
    seen = [float(r["edge_radius"]) for r in grown if int(r[f"front_{strain}"]) > 0]
    return (seen[-1] / r0 if seen else None), float(grown[-1]["edge_radius"]) / r0
