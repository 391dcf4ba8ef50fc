"""What the study collectors share (scripts/genetics-collect.py, scripts/range-mixed-collect.py): copying a finished
sweep task's small files — the ones `colony figures` redraws the across-run panels from — into the repository."""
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
