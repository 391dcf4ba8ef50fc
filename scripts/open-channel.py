"""The open channel's steady state (issue 20, docs/VALIDATION.md "Open channel"): cell count N(t) and, over the
steady window, its mean and spread, and the nematic order along the channel axis, S_x = <cos 2θ>, in bands across it.
  python scripts/open-channel.py RUN [T_STEADY] [BANDS]
RUN: a `colony run --config docs/examples/open-channel.toml` directory. Needs numpy and gsd (.venv-test has both)."""
import sys

import gsd.hoomd
import numpy as np

run = sys.argv[1]
t_steady = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
bands = int(sys.argv[3]) if len(sys.argv) > 3 else 5
times, counts, ys, c2, dev = [], [], [], [], []
with gsd.hoomd.open(f"{run}/trajectory.gsd") as traj:
    for f in traj:
        t = float(f.log["time"][0])
        times.append(t)
        counts.append(f.particles.N)
        if t >= t_steady and f.particles.N:
            q = f.particles.orientation
            theta = 2 * np.arctan2(q[:, 3], q[:, 0])
            ys.append(f.particles.position[:, 1])
            c2.append(np.cos(2 * theta))
            dev.append((theta + np.pi / 2) % np.pi - np.pi / 2)
times, counts = np.array(times), np.array(counts)
steady = counts[times >= t_steady]
print(f"frames {len(times)}, t = {times[0]:.2f} … {times[-1]:.2f}; steady window t ≥ {t_steady}: {len(steady)} frames")
print(f"N: mean {steady.mean():.1f}, s.d. {steady.std(ddof=1):.1f}, range {steady.min()}–{steady.max()}")
half = len(steady) // 2
print(f"N, first / second half of the window: {steady[:half].mean():.1f} / {steady[half:].mean():.1f}")
y, c = np.concatenate(ys), np.concatenate(c2)
d = np.concatenate(dev)
print(f"S_x = <cos 2θ> over the window: {c.mean():.4f} ({len(c)} rod-frames); rms angle to the axis {np.sqrt((d**2).mean()):.4f} rad, largest {np.abs(d).max():.3f}")
half_width = float(sys.argv[4]) if len(sys.argv) > 4 else 0.5
edges = np.linspace(-half_width, half_width, bands + 1)
for lo, hi in zip(edges[:-1], edges[1:]):
    m = (y >= lo) & (y < hi)
    print(f"  y ∈ [{lo:+.2f}, {hi:+.2f}): S_x = {c[m].mean():.4f} ({m.sum()} rod-frames)")
