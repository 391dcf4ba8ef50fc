"""Division axes at a = 1 and 2 (docs/REPRODUCTION.md, section 10-12): τ̄ and H0 at N = 8,000 of colonies grown with
η = π/2 (isotropic division axes; RUNS/iso8k-aA-sS, each analysed by `colony analyze`) against the study's colonies
(η = 0.01; their frames.csv interpolated linearly in ln N between the frames on either side of 8,000):
  python3 scripts/division-axes.py docs/reproduction/paper-implicit/tasks RUNS [OUT.csv]"""
import csv, glob, json, math, sys, tomllib

from sweep_tables import mean_se

N = 8000
rows = []
if len(sys.argv) not in (3, 4):
    print("usage: division-axes.py STUDY_TASKS RUNS [OUT.csv]", file=sys.stderr)
    sys.exit(2)
study, runs = sys.argv[1], sys.argv[2]
for t in sorted(glob.glob(f"{study}/*/")):
    with open(f"{t}config.toml", "rb") as f:
        cfg = tomllib.load(f)
    a, seed = float(cfg["aspect_ratio"]), int(cfg["seed"])
    if a not in (1.0, 2.0):
        continue
    fr = [r for r in csv.DictReader(open(f"{t}run/analysis/frames.csv")) if r["tau_mean"] and r["H0"]]
    k = next(i for i, r in enumerate(fr) if int(r["n_cells"]) >= N)
    lo, hi = fr[k - 1], fr[k]
    w = (math.log(N) - math.log(int(lo["n_cells"]))) / (math.log(int(hi["n_cells"])) - math.log(int(lo["n_cells"])))
    val = lambda key: (1 - w) * float(lo[key]) + w * float(hi[key])
    rows.append(dict(aspect_ratio=a, division_noise=0.01, seed=seed, source=f"study task {t.split('/')[-2]} (frames {lo['frame']}, {hi['frame']}: N {lo['n_cells']}, {hi['n_cells']})",
                     tau_bar=val("tau_mean"), H0=val("H0"), S=val("S")))
for d in sorted(glob.glob(f"{runs}/iso8k-a*-s*/analysis/summary.json")):
    name = d.split("/")[-3]; a = float(name.split("-a")[1].split("-s")[0]); seed = int(name.split("-s")[1])
    s = json.load(open(d))
    assert s["n_cells"] >= N
    rows.append(dict(aspect_ratio=a, division_noise=math.pi / 2, seed=seed, source=f"colony run --aspect-ratio {a:g} --seed {seed} --division-noise 1.5707963267948966 --max-cells 8000 --frame-interval 0.05 (N = {s['n_cells']:.0f})",
                     tau_bar=s["tau_bar"], H0=s["H0_mean"], S=s["S"]))
out = sys.argv[3] if len(sys.argv) > 3 else None
if out:
    with open(out, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0]))
        wr.writeheader()
        for r in rows:
            wr.writerow(r)
print("| a | division axes | colonies | τ̄ at 8,000 rods | H0·l0 | S |")
print("|---|---|---|---|---|---|")
for a in (1.0, 2.0):
    for eta, label in ((0.01, "inherited, η = 0.01 (the study)"), (math.pi / 2, "isotropic, η = π/2")):
        sel = [r for r in rows if r["aspect_ratio"] == a and r["division_noise"] == eta]
        if not sel:
            continue
        t, h, s = (mean_se([r[k] for r in sel]) for k in ("tau_bar", "H0", "S"))
        print(f"| {a:g} | {label} | {len(sel)} | {t[0]:.2f} ± {t[1]:.2f} | {h[0]:.3f} ± {h[1]:.3f} | {s[0]:.3f} |")
