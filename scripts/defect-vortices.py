#!/usr/bin/env python3
"""Vorticity around an isolated ±1/2 defect (seed Fig. 2c/f; claim 6 of docs/REPRODUCTION.md).

    .venv-test/bin/python scripts/defect-vortices.py RUN [RUN ...] --charge +0.5 [--sigma 2,4,8] [--frames 10:31]
        [--colony target/release/colony] [--json OUT] [--npz OUT]

For each run and frame: coarse-grain the rods' velocities with the seed's kernel (Eq. 2: tanh box of the
rod's length and diameter, smoothing length σ in units of d0), density-normalised, on a grid of spacing
d0/2 around the defect core; ω = ∂x v_y − ∂y v_x by centred differences. The core and its heading come
from `colony analyze defects` (σ = 2 d0, the defect the colony was started from: the one nearest the
colony's centre of mass). The field is turned into the defect's frame (x' along the heading p for +1/2;
for −1/2 along one of the three directions where the director is radial, fitted to the rods near the core) and sampled on rings of
radius ρ ∈ [ρ0, ρ1] around the core. Reported:

  m-th angular mode  w_m = ⟨ω(ρ, φ') sin(m φ')⟩ / ⟨ω²⟩^½, m = 1 (a +1/2 defect's pair of opposite lobes
  across its axis, Giomi 2014) and m = 3 (a −1/2 defect's six alternating lobes), and the antisymmetry
  A = −⟨ω(x', y') ω(x', −y')⟩ / ⟨ω²⟩ ∈ [−1, 1] (1: ω flips sign across the heading axis).

Noise: for each frame, the same statistics with φ' taken relative to a random direction instead of the
heading (a null, 20 draws) give the spread expected without any pattern locked to the defect.
This is an independent implementation of the kernel (numpy, not colony's Rust); at σ = 2 d0 its ω is
compared with colony's own `vorticity.npy` in the printed `check` line."""
import argparse, json, math, subprocess, sys
import numpy as np
import gsd.hoomd

ap = argparse.ArgumentParser()
ap.add_argument("runs", nargs="+")
ap.add_argument("--charge", type=float, required=True)
ap.add_argument("--sigma", default="2")
ap.add_argument("--frames", default="10:")
ap.add_argument("--rho", default="0.5,2.0", help="ring radii, l0")
ap.add_argument("--colony", default="target/release/colony")
ap.add_argument("--json")
ap.add_argument("--npz", help="mean ω maps in the defect frame, per σ (x', y' ∈ [−2, 2] l0)")
ap.add_argument("--check", action="store_true", help="compare ω at σ = 2 d0 with colony's vorticity.npy")
args = ap.parse_args()
sigmas = [float(s) for s in args.sigma.split(",")]
rho0, rho1 = (float(x) for x in args.rho.split(","))


def coarse_velocity(pos, theta, length, vel, d0, sigma, xs, ys):
    """Σ h_i v_i / Σ h_i on the grid xs × ys (seed Eq. 2 kernel), restricted to |Δ| ≤ l/2 + 4σ."""
    X, Y = np.meshgrid(xs, ys)
    num_x = np.zeros_like(X); num_y = np.zeros_like(X); den = np.zeros_like(X)
    h = xs[1] - xs[0]
    for (x, y), th, l, (vx, vy) in zip(pos, theta, length, vel):
        reach = l / 2 + 4 * sigma
        i0 = max(0, int((x - reach - xs[0]) / h)); i1 = min(len(xs), int((x + reach - xs[0]) / h) + 2)
        j0 = max(0, int((y - reach - ys[0]) / h)); j1 = min(len(ys), int((y + reach - ys[0]) / h) + 2)
        if i0 >= i1 or j0 >= j1:
            continue
        dx = X[j0:j1, i0:i1] - x; dy = Y[j0:j1, i0:i1] - y
        c, s = math.cos(th), math.sin(th)
        a = c * dx + s * dy; b = -s * dx + c * dy
        k = 0.25 * (np.tanh((a + l / 2) / sigma) - np.tanh((a - l / 2) / sigma)) * \
            (np.tanh((b + d0 / 2) / sigma) - np.tanh((b - d0 / 2) / sigma))
        num_x[j0:j1, i0:i1] += k * vx; num_y[j0:j1, i0:i1] += k * vy; den[j0:j1, i0:i1] += k
    with np.errstate(invalid="ignore", divide="ignore"):
        return num_x / den, num_y / den, den


def vorticity(vx, vy, h):
    w = np.full_like(vx, np.nan)
    w[1:-1, 1:-1] = (vy[1:-1, 2:] - vy[1:-1, :-2]) / (2 * h) - (vx[2:, 1:-1] - vx[:-2, 1:-1]) / (2 * h)
    return w


def defects_of(run, frame):
    out = subprocess.run([args.colony, "analyze", "defects", run, "--frames", str(frame), "--json", "-q"],
                         capture_output=True, text=True, check=True).stdout
    d = json.loads(out)
    return d["defects"] if "defects" in d else d["frames"][0]["defects"]


def ring_stats(w, xs, ys, cx, cy, phi_ref, m_list, rng_phis):
    """Modes and antisymmetry of ω on rings ρ0 ≤ ρ ≤ ρ1 about (cx, cy), angles from phi_ref."""
    h = xs[1] - xs[0]
    rho = np.arange(rho0, rho1 + 1e-9, h)
    phi = np.linspace(-math.pi, math.pi, 144, endpoint=False)
    R, P = np.meshgrid(rho, phi)
    def sample(ref):
        gx = cx + R * np.cos(P + ref); gy = cy + R * np.sin(P + ref)
        fi = (gx - xs[0]) / h; fj = (gy - ys[0]) / h
        i = np.floor(fi).astype(int); j = np.floor(fj).astype(int)
        ok = (i >= 0) & (j >= 0) & (i < len(xs) - 1) & (j < len(ys) - 1)
        i = np.clip(i, 0, len(xs) - 2); j = np.clip(j, 0, len(ys) - 2)
        tx = fi - i; ty = fj - j
        v = (w[j, i] * (1 - tx) * (1 - ty) + w[j, i + 1] * tx * (1 - ty) + w[j + 1, i] * (1 - tx) * ty
             + w[j + 1, i + 1] * tx * ty)
        return np.where(ok, v, np.nan)
    def stats_of(S):
        good = ~np.isnan(S)
        norm = math.sqrt(np.nanmean(S ** 2))
        res = {f"w{m}": float(np.nanmean(S * np.sin(m * P)) * 2 / norm) for m in m_list}
        mirror = S[::-1, :]  # φ → −φ (phi grid is symmetric up to one sample: shift it)
        mirror = np.roll(mirror, 1, axis=0)
        res["A"] = float(-np.nanmean(S * mirror) / np.nanmean(S ** 2))
        res["coverage"] = float(good.mean())
        return res
    main = stats_of(sample(phi_ref))
    null = [stats_of(sample(r)) for r in rng_phis]
    return main, null


def bilinear(w, xs, ys, gx, gy):
    h = xs[1] - xs[0]
    fi = (gx - xs[0]) / h; fj = (gy - ys[0]) / h
    i = np.floor(fi).astype(int); j = np.floor(fj).astype(int)
    ok = (i >= 0) & (j >= 0) & (i < len(xs) - 1) & (j < len(ys) - 1)
    i = np.clip(i, 0, len(xs) - 2); j = np.clip(j, 0, len(ys) - 2)
    tx = fi - i; ty = fj - j
    v = (w[j, i] * (1 - tx) * (1 - ty) + w[j, i + 1] * tx * (1 - ty) + w[j + 1, i] * (1 - tx) * ty
         + w[j + 1, i + 1] * tx * ty)
    return np.where(ok, v, np.nan)


def check_against_colony(run, k, pos, theta, length, vel, d0):
    """Our ω at σ = 2 d0 on colony's own grid vs colony's vorticity.npy (masked points)."""
    import tempfile, os
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([args.colony, "analyze", "fields", run, "--frames", str(k), "--out", tmp, "-q"], check=True)
        g = f"{tmp}/grids/frame_{k}"
        meta = json.load(open(f"{g}/vorticity.json"))
        w_c = np.load(f"{g}/vorticity.npy"); mask = np.load(f"{g}/mask.npy")
    ny, nx = meta["shape"]; h = meta["spacing"]
    xs = meta["origin"][0] + h * np.arange(nx); ys = meta["origin"][1] + h * np.arange(ny)
    vx, vy, _ = coarse_velocity(pos, theta, length, vel, d0, 2 * d0, xs, ys)
    w = vorticity(vx, vy, h)
    ok = (mask > 0) & ~np.isnan(w) & ~np.isnan(w_c)
    ok[0, :] = ok[-1, :] = ok[:, 0] = ok[:, -1] = False
    diff = np.abs(w[ok] - w_c[ok])
    return {"points": int(ok.sum()), "max_abs_diff": float(diff.max()), "rms_colony": float(np.sqrt((w_c[ok] ** 2).mean())),
            "corr": float(np.corrcoef(w[ok], w_c[ok])[0, 1])}


MAP = np.arange(-2.0, 2.0001, 0.05)
maps = {sg: [] for sg in sigmas}
results = []
rng = np.random.default_rng(7)
for run in args.runs:
    traj = gsd.hoomd.open(run + "/trajectory.gsd")
    params = json.load(open(run + "/run.json"))["params"]
    d0 = 1.0 / params["aspect_ratio"]
    sl = slice(*[int(x) if x else None for x in args.frames.split(":")])
    for k in range(len(traj))[sl]:
        fr = traj[k]
        q = fr.particles.orientation.astype(float)
        theta = 2 * np.arctan2(q[:, 3], q[:, 0])
        pos = fr.particles.position[:, :2].astype(float)
        length = fr.log["particles/length"].astype(float)
        vel = fr.log["particles/velocity"][:, :2].astype(float)
        com = pos.mean(0)
        ds = [d for d in defects_of(run, k) if abs(d["charge"] - args.charge) < 1e-9]
        if not ds:
            continue
        core = min(ds, key=lambda d: math.hypot(d["x"] - com[0], d["y"] - com[1]))
        cx, cy = core["x"], core["y"]
        if args.charge > 0:
            hx, hy = core["heading"] if isinstance(core.get("heading"), list) else (core["heading_x"], core["heading_y"])
            ref = math.atan2(hy, hx)
        else:
            # the threefold axes: where the −1/2 director θ = −φ/2 + θ0 is radial, φ = 2θ0/3 + 2πk/3;
            # θ0 fitted to the rods at 0.5–2 l0 from the core, θ0 = ½ arg Σ exp(2i(θ_j + φ_j/2))
            rel = pos - [cx, cy]; rj = np.hypot(rel[:, 0], rel[:, 1]); phj = np.arctan2(rel[:, 1], rel[:, 0])
            near = (rj > 0.5) & (rj < 2.0)
            theta0 = 0.5 * np.angle(np.exp(2j * (theta[near] + phj[near] / 2)).sum())
            ref = 2 * theta0 / 3
        h = d0 / 2
        xs = np.arange(cx - rho1 - 1.0, cx + rho1 + 1.0 + h / 2, h)
        ys = np.arange(cy - rho1 - 1.0, cy + rho1 + 1.0 + h / 2, h)
        row = {"run": run, "frame": k, "time": float(fr.log["time"][0]) if "time" in fr.log else None,
               "n": int(fr.particles.N), "core": [cx, cy], "core_from_com": math.hypot(cx - com[0], cy - com[1])}
        for sg in sigmas:
            vx, vy, den = coarse_velocity(pos, theta, length, vel, d0, sg * d0, xs, ys)
            w = vorticity(vx, vy, h)
            ms = [1, 3]
            main, null = ring_stats(w, xs, ys, cx, cy, ref, ms, rng.uniform(-math.pi, math.pi, 20))
            Xp, Yp = np.meshgrid(MAP, MAP)
            c_, s_ = math.cos(ref), math.sin(ref)
            maps[sg].append(bilinear(w, xs, ys, cx + c_ * Xp - s_ * Yp, cy + s_ * Xp + c_ * Yp))
            row[f"sigma{sg:g}"] = {"main": main, "null_sd": {key: float(np.std([n[key] for n in null])) for key in main},
                                  "null_mean": {key: float(np.mean([n[key] for n in null])) for key in main},
                                  "omega_rms": float(np.sqrt(np.nanmean(w ** 2)))}
        if args.check and k == range(len(traj))[sl][-1]:
            row["check"] = check_against_colony(run, k, pos, theta, length, vel, d0)
            print("check", row["check"])
        results.append(row)
        s = row[f"sigma{sigmas[0]:g}"]
        print(f"{run} frame {k} t={row['time']} N={row['n']} core {row['core_from_com']:.2f} l0 from com: "
              + "  ".join(f"σ={sg:g}d0 w1 {row[f'sigma{sg:g}']['main']['w1']:+.2f} w3 {row[f'sigma{sg:g}']['main']['w3']:+.2f} "
                          f"A {row[f'sigma{sg:g}']['main']['A']:+.2f} (null sd w1 {row[f'sigma{sg:g}']['null_sd']['w1']:.2f})" for sg in sigmas),
              flush=True)

if args.json:
    json.dump(results, open(args.json, "w"), indent=1)
if args.npz:
    np.savez(args.npz, grid=MAP, **{f"sigma{sg:g}": np.nanmean(np.array(m), axis=0) for sg, m in maps.items()},
             **{f"count_sigma{sg:g}": np.sum(~np.isnan(np.array(m)), axis=0) for sg, m in maps.items()})
# summary over all frames of all runs: mean ± s.e. over runs of the per-run mean
for sg in sigmas:
    for key in ("w1", "w3", "A"):
        per_run = {}
        for r in results:
            per_run.setdefault(r["run"], []).append(r[f"sigma{sg:g}"]["main"][key])
        mrun = np.array([np.mean(v) for v in per_run.values()])
        se = mrun.std(ddof=1) / math.sqrt(len(mrun)) if len(mrun) > 1 else float("nan")
        print(f"summary σ={sg:g}d0 {key}: {mrun.mean():+.3f} ± {se:.3f} over {len(mrun)} runs "
              f"({sum(len(v) for v in per_run.values())} frames); per run " + " ".join(f"{v:+.2f}" for v in mrun))
