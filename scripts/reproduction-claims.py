#!/usr/bin/env python3
"""The numbers behind docs/REPRODUCTION.md, from the study's committed tables (no trajectories):
    .venv-test/bin/python scripts/reproduction-claims.py docs/reproduction/paper-implicit [--json OUT]
(numpy and scipy: `bash scripts/setup-python.sh scipy`). Prints one markdown block per claim of the
seed; error bars are over colonies (seeds) unless a line says otherwise, because rows of one colony
(defects of consecutive frames, cells of one colony) are not independent."""
import csv, glob, json, math, sys, tomllib
import numpy as np
from scipy import stats
from fits import broken_stick

root = sys.argv[1]
json_out = sys.argv[sys.argv.index("--json") + 1] if "--json" in sys.argv else None
DEFECT_A = 10.0  # the seed pools its defect statistics over 10 colonies at a = 10 (Fig. 4)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    def num(v):
        return float(v) if v not in ("", None) else math.nan
    return {k: np.array([num(r[k]) for r in rows]) for k in (rows[0].keys() if rows else [])}


runs = []
for d in sorted(glob.glob(f"{root}/tasks/*")):
    if not glob.glob(f"{d}/done.json"):
        continue
    cfg = tomllib.load(open(f"{d}/config.toml", "rb"))
    runs.append({
        "task": d.split("/")[-1], "dir": d, "a": float(cfg["aspect_ratio"]), "seed": cfg["seed"],
        "summary": json.load(open(f"{d}/run/analysis/summary.json")),
        "run": json.load(open(f"{d}/run/run.json")),
    })
aspects = sorted({r["a"] for r in runs})
by_a = {a: [r for r in runs if r["a"] == a] for a in aspects}
out = {}


def mean_se(x):
    x = np.asarray([v for v in x if v is not None and not math.isnan(v)], float)
    if len(x) == 0:
        return math.nan, math.nan, 0
    return x.mean(), (x.std(ddof=1) / math.sqrt(len(x)) if len(x) > 1 else math.nan), len(x)


def fmt(m, e, n, digits=2):
    return f"{m:.{digits}f} ± {e:.{digits}f} (n = {n})"


def ttest_zero(x):
    x = np.asarray(x, float)
    x = x[~np.isnan(x)]
    t = stats.ttest_1samp(x, 0.0)
    return t.statistic, t.pvalue


print(f"# {len(runs)} colonies: " + ", ".join(f"a = {a:g}: {len(by_a[a])}" for a in aspects))
total_run = sum(r["run"]["wall_time_s"] for r in runs)
# done.json times the task's last attempt only: for a run resumed across sessions that is its last segment, while
# run.json's wall time sums every segment, so the larger of the two is taken (that task's analysis then uncounted)
total_task = sum(max(json.load(open(f"{r['dir']}/done.json"))["seconds"], r["run"]["wall_time_s"]) for r in runs)
print(f"wall time: growth {total_run / 3600:.2f} h, growth + analysis {total_task / 3600:.2f} h (sum over tasks, 1 thread "
      "each; a resumed run's analysis not counted)")
out["wall_time_s"] = {"growth": total_run, "task": total_task, "colonies": len(runs)}

# ---- claims 9-12: across aspect ratios ----------------------------------------------------------------
print("\n## across aspect ratios (claims 9-12): mean ± s.e. over seeds [s.d. over seeds]")
print("| a | n | τ̄ final | s.d. of τ_i in a colony (seed's bar) | H0 (1/l0) | H0·d0 | correlation length final (l0) | (d0) | mean over frames (l0) |")
print("|---|---|---|---|---|---|---|---|---|")
table = []
for a in aspects:
    s = [r["summary"] for r in by_a[a]]
    tau = [x["tau_bar"] for x in s]
    h0 = [x["H0_mean"] for x in s]
    nan = lambda v: math.nan if v is None else v
    xi = [nan(x["correlation_length"]) for x in s]
    xim = [nan(x["correlation_length_mean"]) for x in s]
    tsd = [x["tau_sd"] for x in s]
    row = {"a": a, "n": len(s)}
    cells = []
    for name, vals, dig in (("tau", tau, 2), ("tau_sd_in_colony", tsd, 2), ("H0", h0, 3),
                            ("H0_d0", [v / a for v in h0], 3), ("xi", xi, 2), ("xi_d0", [v * a for v in xi], 1),
                            ("xi_mean", xim, 2)):
        m, e, n = mean_se(vals)
        sd = np.nanstd(np.asarray(vals, float), ddof=1) if n > 1 else math.nan
        row[name] = {"mean": m, "se": e, "sd": sd}
        cells.append(f"{m:.{dig}f} ± {e:.{dig}f} [{sd:.{dig}f}]" if name != "tau_sd_in_colony" else f"{m:.2f}")
    # g_N decay read off order.csv (last frame): cos2 = (g_N − 1/4)/(3/4) near r = 1, 2, 4 l0 and 5, 20 d0
    c2 = {}
    for rr in by_a[a]:
        o = read_csv(f"{rr['dir']}/run/analysis/order.csv")
        for label, r0 in (("1l0", 1.0), ("2l0", 2.0), ("4l0", 4.0), ("5d0", 5 / a), ("20d0", 20 / a)):
            k = np.nanargmin(np.abs(o["r"] - r0) + np.where(np.isnan(o["cos2"]), np.inf, 0))
            c2.setdefault(label, []).append(o["cos2"][k])
    row["cos2"] = {k: {"mean": float(np.mean(v)), "sd": float(np.std(v, ddof=1)) if len(v) > 1 else math.nan} for k, v in c2.items()}
    row["xi_null"] = int(sum(math.isnan(v) for v in xi))
    table.append(row)
    print(f"| {a:g} | {len(s)} | " + " | ".join(cells) + f" | nulls {row['xi_null']} | " +
          " ".join(f"cos2({k}) {v['mean']:.2f}" for k, v in row["cos2"].items()) + " |")
out["by_aspect"] = table

# consecutive differences of τ̄ (claim 11): Welch t-tests
print("\nτ̄ step between consecutive aspect ratios (Welch t, two-sided p):")
for a0, a1 in zip(aspects, aspects[1:]):
    x0 = [r["summary"]["tau_bar"] for r in by_a[a0]]
    x1 = [r["summary"]["tau_bar"] for r in by_a[a1]]
    if len(x0) > 1 and len(x1) > 1:
        t = stats.ttest_ind(x1, x0, equal_var=False)
        print(f"  {a0:g} → {a1:g}: Δτ̄ = {np.mean(x1) - np.mean(x0):+.2f}, t = {t.statistic:.1f}, p = {t.pvalue:.2g}")
# a = 1 against a = 2: the round-cell end, where τ̄ does not continue the rise (so it is left out of the fit)
if 1.0 in by_a and 2.0 in by_a:
    for key, name in (("tau_bar", "τ̄"), ("H0_mean", "H0·l0")):
        x1 = [r["summary"][key] for r in by_a[1.0]]
        x2 = [r["summary"][key] for r in by_a[2.0]]
        print(f"a = 1 ({len(x1)} colonies) against a = 2 ({len(x2)}): {name} {np.mean(x1):.3f} vs {np.mean(x2):.3f}, "
              f"difference {np.mean(x1) - np.mean(x2):+.3f} = {(np.mean(x1) - np.mean(x2)) / np.std(x2, ddof=1):+.1f} s.d. of a = 2's colonies")
    # when a = 1 passes a = 2: τ̄ at the first frame with N ≥ N_k (tau_time.csv), per aspect ratio
    sizes = (500, 1000, 2000, 4000, 8000, 16000, 24000)
    print("τ̄ at the first frame with N ≥ N_k, mean ± s.e. over colonies:")
    print("| a | " + " | ".join(f"N ≥ {n:,}" for n in sizes) + " |")
    print("|---|" + "---|" * len(sizes))
    out["tau_by_size"] = {}
    for a in (1.0, 2.0, 3.0):
        if a not in by_a:
            continue
        tts = [read_csv(f"{rr['dir']}/run/analysis/tau_time.csv") for rr in by_a[a]]
        cols = []
        for n in sizes:
            v = []
            for tt in tts:
                k = np.flatnonzero((tt["n_cells"] >= n) & ~np.isnan(tt["tau_mean"]))
                if len(k):
                    v.append(tt["tau_mean"][k[0]])
            cols.append(mean_se(v))
        out["tau_by_size"][f"{a:g}"] = [{"n": n, "mean": m, "se": e, "colonies": c} for n, (m, e, c) in zip(sizes, cols)]
        print(f"| {a:g} | " + " | ".join(f"{m:.2f} ± {e:.2f}" for m, e, _ in cols) + " |")
    s1 = [r["summary"]["S"] for r in by_a[1.0]]
    print(f"a = 1: global nematic order S at the last frame {min(s1):.4f}–{max(s1):.4f} (disks feel no torque, so each "
          "keeps the founder's axis up to the division kicks)")
# broken-stick fit τ̄(a) = c + s·min(a, a*) over the colonies with a ≥ 2: the plateau onset a*, and its 95 % profile
# interval (scripts/fits.py)
fit = [r for r in runs if r["a"] >= 2.0]
A = np.array([r["a"] for r in fit]); T = np.array([r["summary"]["tau_bar"] for r in fit])
astar, coef, (ok_lo, ok_hi) = broken_stick(A, T)
ok = [ok_lo, ok_hi]
print(f"broken-stick fit of τ̄(a) over the {len(T)} colonies with a ≥ 2: plateau from a* = {astar:.2f} (95 % profile interval {min(ok):.2f}–{max(ok):.2f}), "
      f"slope below {coef[1]:.3f} per unit a, plateau τ̄ = {coef[0] + coef[1] * astar:.2f}")
out["tau_breakpoint"] = {"a_star": astar, "lo": min(ok), "hi": max(ok), "slope": coef[1], "plateau": coef[0] + coef[1] * astar}

# claim 10: τ̄ rises with time
print("\n## claim 10: τ̄(t) rises with time")
rhos = []
for r in runs:
    tt = read_csv(f"{r['dir']}/run/analysis/tau_time.csv")
    ok_ = ~np.isnan(tt["tau_mean"]) & (tt["n_cells"] >= 100)
    rho = stats.spearmanr(tt["time"][ok_], tt["tau_mean"][ok_]).statistic
    rhos.append(rho)
print(f"Spearman ρ(t, τ̄) over frames with N ≥ 100, per colony: min {min(rhos):.3f}, median {np.median(rhos):.3f} ({len(rhos)} colonies)")
out["tau_time_spearman"] = {"min": min(rhos), "median": float(np.median(rhos))}

# claim 8: FTLE
print("\n## claim 8: FTLE (window 10 frames = 0.45 l0/g), per colony means over windows")
for a in aspects:
    s = [r["summary"] for r in by_a[a]]
    m, e, n = mean_se([x["ftle_mean"] for x in s]); mr, er, _ = mean_se([x["ftle_relative_mean"] for x in s])
    md, ed, _ = mean_se([x["dilation_rate"] for x in s])
    print(f"  a = {a:g}: FTLE {m:.2f} ± {e:.2f}, ½ d ln A/dt {md:.2f}, relative {mr:.2f} ± {er:.2f} (n = {n})")

# ---- claims 1-5: defects at a = 10, pooled over its colonies ------------------------------------------------
dr = by_a.get(DEFECT_A, [])
print(f"\n## defects at a = {DEFECT_A:g} ({len(dr)} colonies)")
per = {k: [] for k in ("vp_track", "vp_field", "frac_vp_pos", "rad_plus", "rad_minus", "speed_plus", "speed_minus",
                       "cos_head", "cos_head_inner", "cos_head_rim", "vp_tangential_inner", "vp_tangential", "vp_relative", "speed_tail_minus_minus_plus", "net", "pair_birth", "pair_birth_null", "pair_death", "pair_death_null",
                       "corr_counts")}
def radius_fraction(t, f):
    """r/R per row: r = distance from the colony's centre of mass, recovered from the rows' own unit vectors r̂
    (each row: position = com + r r̂; com by least squares over the frame's rows, ≥ 2 of them), R = √(mask
    area/π) of the frame (frames.csv)."""
    R = dict(zip(f["frame"].astype(int), np.sqrt(f["mask_area"] / math.pi)))
    frames = t["frame"].astype(int)
    rr = np.full(len(frames), np.nan)
    for k in np.unique(frames):
        m = frames == k
        if m.sum() < 2:
            continue
        P = np.column_stack([t["x"][m], t["y"][m]]); U = np.column_stack([t["radial_x"][m], t["radial_y"][m]])
        N = np.column_stack([-U[:, 1], U[:, 0]])
        c = np.linalg.lstsq(N, (N * P).sum(1), rcond=None)[0]
        rr[m] = np.hypot(*(P - c).T)
    return rr / np.array([R.get(k, np.nan) for k in frames])


pooled_vp = []
pooled_angle = []
rng = np.random.default_rng(1)
for r in dr:
    t = read_csv(f"{r['dir']}/run/analysis/tracks.csv")
    plus = t["charge"] > 0
    v = np.column_stack([t["vx_track"], t["vy_track"]]); vf = np.column_stack([t["vx_field"], t["vy_field"]])
    p = np.column_stack([t["heading_x"], t["heading_y"]]); rh = np.column_stack([t["radial_x"], t["radial_y"]])
    vp = (v * p).sum(1); vpf = (vf * p).sum(1)
    okp = plus & ~np.isnan(vp)
    per["vp_track"].append(np.nanmean(vp[okp])); per["vp_field"].append(np.nanmean(vpf[plus & ~np.isnan(vpf)]))
    per["frac_vp_pos"].append(np.mean(vp[okp] > 0)); pooled_vp.extend(vp[okp])
    rad = (v * rh).sum(1); sp = np.hypot(v[:, 0], v[:, 1])
    # v·p without the radial part: (v − (v·r̂) r̂)·p, the part of v·p that expansion along r̂ cannot give
    pr = (p * rh).sum(1)
    vpt = vp - rad * pr
    per["vp_tangential"].append(np.nanmean(vpt[okp]))
    # v·p relative to the flow at the core: (v_track − v_field)·p
    per["vp_relative"].append(np.nanmean((vp - vpf)[okp & ~np.isnan(vpf)]))
    per["rad_plus"].append(np.nanmean(rad[plus])); per["rad_minus"].append(np.nanmean(rad[~plus]))
    per["speed_plus"].append(np.nanmean(sp[plus])); per["speed_minus"].append(np.nanmean(sp[~plus]))
    q90 = np.nanpercentile(sp, 90)  # the fast tail (seed: "higher speeds are somewhat more common for −1/2")
    per["speed_tail_minus_minus_plus"].append(np.nanmean(sp[~plus] > q90) - np.nanmean(sp[plus] > q90))
    ang = t["heading_angle"][plus & ~np.isnan(t["heading_angle"])]
    per["cos_head"].append(np.mean(np.cos(ang))); pooled_angle.extend(ang)
    f = read_csv(f"{r['dir']}/run/analysis/frames.csv")
    rel = radius_fraction(t, f)
    hk = plus & ~np.isnan(t["heading_angle"])
    per["cos_head_inner"].append(np.mean(np.cos(t["heading_angle"][hk & (rel < 0.5)])))
    per["cos_head_rim"].append(np.mean(np.cos(t["heading_angle"][hk & (rel >= 0.9)])))
    per["vp_tangential_inner"].append(np.nanmean(vpt[okp & (rel < 0.5)]))
    okf = f["n_cells"] >= 1000
    per["net"].append(np.mean(f["defects_plus"][okf] - f["defects_minus"][okf]) / 2)
    per["corr_counts"].append(stats.pearsonr(f["defects_plus"][okf], f["defects_minus"][okf]).statistic)
    # births and deaths: a track's first / last frame; paired if an opposite-charge track starts / ends within
    # one frame and 1 l0 (= 5 σ at a = 10). Null: the same with the partner's frames shifted by a random offset.
    ids = t["track"].astype(int)
    first_frame = int(np.nanmin(t["frame"]))
    last_frame = int(np.nanmax(t["frame"]))
    ev = {"birth": [], "death": []}
    for k in np.unique(ids):
        m = ids == k
        fr = t["frame"][m]; i0 = np.argmin(fr); i1 = np.argmax(fr)
        ch = t["charge"][m][0]
        if fr[i0] > first_frame:
            ev["birth"].append((fr[i0], t["x"][m][i0], t["y"][m][i0], ch))
        if fr[i1] < last_frame:
            ev["death"].append((fr[i1], t["x"][m][i1], t["y"][m][i1], ch))
    for kind in ("birth", "death"):
        e = np.array(ev[kind])
        if len(e) == 0:
            per[f"pair_{kind}"].append(math.nan); per[f"pair_{kind}_null"].append(math.nan); continue
        pl = e[e[:, 3] > 0]; mi = e[e[:, 3] < 0]
        def frac(shift):
            hits = 0
            for fr_, x_, y_, _ in pl:
                near = (np.abs(mi[:, 0] + shift - fr_) <= 1) & (np.hypot(mi[:, 1] - x_, mi[:, 2] - y_) <= 1.0)
                hits += bool(near.any())
            return hits / max(len(pl), 1)
        per[f"pair_{kind}"].append(frac(0))
        per[f"pair_{kind}_null"].append(np.mean([frac(s) for s in rng.choice([-12, -9, -6, 6, 9, 12], 6)]))

for k, v in per.items():
    m, e, n = mean_se(v)
    line = f"  {k}: {fmt(m, e, n, 3)}"
    if k in ("vp_track", "vp_field", "cos_head", "cos_head_inner", "cos_head_rim", "vp_tangential_inner", "vp_tangential", "vp_relative", "speed_tail_minus_minus_plus", "net"):
        ts, pv = ttest_zero(v); line += f"; t = {ts:.1f}, p = {pv:.2g} (one-sample t over colonies)"
    print(line)
out["defects"] = {k: list(map(float, v)) for k, v in per.items()}
d = np.array(per["rad_minus"]) - np.array(per["rad_plus"])
tt = stats.ttest_1samp(d, 0)
print(f"  radial(−) − radial(+): {d.mean():.3f} ± {d.std(ddof=1) / math.sqrt(len(d)):.3f}, paired t = {tt.statistic:.1f}, p = {tt.pvalue:.2g}")
ratio = np.array(per["rad_plus"]) / np.array(per["speed_plus"]); ratio_m = np.array(per["rad_minus"]) / np.array(per["speed_minus"])
print(f"  ⟨v·r̂⟩/⟨|v|⟩: +1/2 {ratio.mean():.2f}, −1/2 {ratio_m.mean():.2f}; ⟨v·p⟩/⟨|v|⟩ (+1/2) {np.mean(np.array(per['vp_track']) / np.array(per['speed_plus'])):.2f}")
ks = stats.kstest(np.mod(np.array(pooled_angle) + math.pi, 2 * math.pi) - math.pi, stats.uniform(-math.pi, 2 * math.pi).cdf)
print(f"  heading angle vs uniform on (−π, π], pooled rows ({len(pooled_angle)}; not independent): KS D = {ks.statistic:.3f}")
print(f"  pooled v·p rows: {len(pooled_vp)}, fraction > 0: {np.mean(np.array(pooled_vp) > 0):.3f}")

# MSD pooled over colonies, weighted by pairs, and its exponent over the lags with ≥ 10 pairs
for ch in ("plus", "minus"):
    lags = {}
    for r in dr:
        m = read_csv(f"{r['dir']}/run/analysis/msd_{ch}.csv")
        for L, tl, ms, n in zip(m["lag_frames"], m["lag_time"], m["msd"], m["pairs"]):
            if n > 0 and not math.isnan(ms):
                a_ = lags.setdefault(int(L), [0.0, 0.0, 0.0]); a_[0] += tl * n; a_[1] += ms * n; a_[2] += n
    L = sorted(k for k, v in lags.items() if v[2] >= 10)
    tl = np.array([lags[k][0] / lags[k][2] for k in L]); ms = np.array([lags[k][1] / lags[k][2] for k in L])
    sl = np.polyfit(np.log(tl), np.log(ms), 1)[0]
    short = np.polyfit(np.log(tl[:5]), np.log(ms[:5]), 1)[0]
    per_run = [r["summary"][f"msd_exponent_{ch}"] for r in dr]
    m_, e_, n_ = mean_se(per_run)
    print(f"  MSD {ch}: pooled exponent {sl:.2f} over lags {tl[0]:.2f}–{tl[-1]:.2f} l0/g ({len(L)} lags); first 5 lags {short:.2f}; per colony {fmt(m_, e_, n_)}")
    out[f"msd_{ch}"] = {"pooled": sl, "short": short, "per_colony_mean": m_, "per_colony_se": e_}

if json_out:
    json.dump(out, open(json_out, "w"), indent=1, default=float)

# ---- claim 8 (window length): the excess log-stretch beyond uniaxial growth ---------------------------------
# docs/reproduction/ftle-windows/aNNNN_wK.json: `colony analyze ftle RUN --frames=-41: --ftle-window K --json`
# (K = 5, 10, 20, 40 frames: T = 0.2 … 1.95 l0/g over the last 41 frames of colony NNNN). Each cell grows, so
# a material element's area grows at the colony's rate 2c = d ln A/dt; if all of it went into one axis the
# element would stretch at 2c: FTLE ≤ 2c without chaos, up to transients. E(T) = T·(FTLE − 2c) is the
# log-stretch beyond that; chaos makes it grow ∝ λT, a bounded transient leaves it flat. λ∞ = slope of E between
# the two longest windows, per colony; the verdict asks whether λ∞ > 0 across colonies (one-sided t).
fw = sorted(glob.glob(f"{root}/../ftle-windows/a*_w*.json"))
if fw:
    print("\n## claim 8: excess log-stretch E(T) = T·(FTLE − d ln A/dt), last 41 frames of each colony")
    task_a = {r["task"]: r["a"] for r in runs}
    curves = {}
    for f in fw:
        name = f.split("/")[-1][:-5]; task = name.split("_")[0][1:]; w = int(name.split("_w")[1])
        d = json.load(open(f))
        ws = [x for x in d["windows"] if x["n"] > 0]
        if not ws:
            continue
        T = float(np.mean([x["duration"] for x in ws]))
        curves.setdefault(task, []).append((T, d["ftle_mean"], d["dilation_rate"], d["ftle_relative_mean"]))
    lam = {}
    for task, c in sorted(curves.items()):
        c.sort()
        E = [(T, T * (F - 2 * cr)) for T, F, cr, _ in c]
        if len(E) >= 2:
            (T1, E1), (T2, E2) = E[-2], E[-1]
            lam.setdefault(task_a.get(task, math.nan), []).append((E2 - E1) / (T2 - T1))
        print(f"  {task} (a = {task_a.get(task, math.nan):g}): " + ", ".join(
            f"T {T:.2f}: FTLE {F:.2f}, rel {rl:.2f}, E {T * (F - 2 * cr):+.2f}" for T, F, cr, rl in c))
    out["ftle_excess_slope"] = {}
    for a, v in sorted(lam.items()):
        m, e, n = mean_se(v)
        tt = stats.ttest_1samp(v, 0.0, alternative="greater") if n > 1 else None
        upper = m + stats.t.ppf(0.95, n - 1) * e if n > 1 else math.nan
        # how fast the relative FTLE falls with T: slope β of ln(relative) vs ln T over the windows (0 for chaos)
        betas = []
        for task, c in curves.items():
            if task_a.get(task) == a and len(c) >= 3:
                Ts = np.array([x[0] for x in c]); rel = np.array([x[3] for x in c])
                if (rel > 0).all():
                    betas.append(-np.polyfit(np.log(Ts), np.log(rel), 1)[0])
        mb, eb, nb = mean_se(betas)
        print(f"  a = {a:g}: λ∞ = {m:+.3f} ± {e:.3f} g/l0 (n = {n}; one-sided 95 % upper bound {upper:+.3f})"
              + (f", t = {tt.statistic:.1f}, p(λ∞ > 0) = {tt.pvalue:.2g}" if tt else "")
              + f"; relative FTLE ∝ T^−β, β = {mb:.2f} ± {eb:.2f}")
        out["ftle_excess_slope"][str(a)] = {"mean": m, "se": e, "n": n, "upper95": upper, "beta": mb, "beta_se": eb}
    if json_out:
        json.dump(out, open(json_out, "w"), indent=1, default=float)
