#!/usr/bin/python3
"""Our Tang et al. (2017) runs next to the paper's numbers.

    tools/tang2017_compare.py --run dry=DIR --run wet1=DIR [--run wet0.1=DIR ...]
                              [--bed single|double] [--out DIR]

Each --run names a finished `wetbed run` folder (a variant folder of
configs/tang2017/single_spout_liquid.json, say) by its liquid content: dry, wet0.01,
wet0.1 or wet1. Writes to --out (default docs/results/tang2017):

  tang2017_<bed>.md     one table: each headline quantity (the bed height also from the
                        averaged solids-fraction profile at thresholds 0.1, 0.05 and
                        0.01, since the paper names none), the paper's value where it
                        gives one, ours per run, and the ratio ours/paper; then the
                        paper's trends (liquid lowers the mean pressure drop and the
                        circulation rate, raises the pressure-drop fluctuation and the
                        bed height, lowers the Lacey index) checked against ours; the
                        bed-weight figure (N m g / A) from each run's resolved scene
  <bed>_pressure_drop.png   pressure drop against time, runs overlaid
  <bed>_spectrum.png        its power spectral density
  <bed>_bed_profile.png     the time-averaged solids-fraction profile (bed height)
  <bed>_velocity.png        time-averaged vertical particle velocity across the bed at
                            the profile heights (Tang Fig. 7)
  <bed>_lacey.png           the Lacey mixing index against time

Everything is read from the run folders: summary.json observables and the diagnostics'
CSV files (pressure_drop, pressure_drop_spectrum, bed_height_profile,
velocity_profiles_profile, lacey_mixing). Paper values: Tang et al. 2017, Sec. 3.3-3.5
(../shared/papers/tang_2017_multiple_spout_wet.txt).
"""
import argparse
import csv
import json
import math
import os
import sys

# Tang et al. 2017: the numbers the text states (Sec. 3.3.1, 3.4.2, 3.5.2, 3.4.5).
PAPER = {
    "single": {
        "mean_dp": {"dry": 1050.47, "wet1": 1033.88},
        "bed_height": {"dry": 0.250, "wet1": 0.325},
        "lacey": {"dry": 0.838, "wet1": 0.687},
    },
    "double": {
        "mean_dp": {"dry": 2512.82, "wet1": 2429.21},
        "bed_height": {"dry": 0.350, "wet1": 0.400},
    },
}
ORDER = ["dry", "wet0.01", "wet0.1", "wet1"]
LIQUID = {"dry": 0.0, "wet0.01": 1e-4, "wet0.1": 1e-3, "wet1": 1e-2}
G = 9.81


def read_csv(path):
    if not os.path.exists(path):
        return None, None
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return None, None
    header = rows[0]
    cols = [[] for _ in header]
    for r in rows[1:]:
        for k, v in enumerate(r[: len(header)]):
            try:
                cols[k].append(float(v))
            except ValueError:
                cols[k].append(math.nan)
    return header, cols


def obs(summary, model, key):
    v = summary.get("observables", {}).get(model, {}).get(key)
    return v if isinstance(v, (int, float)) else None


def bed_weight(run):
    """N m g / A from the resolved scene: the pressure drop that carries the whole bed."""
    with open(os.path.join(run, "resolved.json")) as f:
        scene = json.load(f)
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    lo, hi = scene["domain"]["lo"], scene["domain"]["hi"]
    area = (hi[0] - lo[0]) * (hi[1] - lo[1])
    mass = 0.0
    for p in scene["particles"]:
        mat = scene["materials"][p["material"]]
        d = mat["diameter"]
        mass += p.get("count", len(p.get("positions", []))) * mat["density"] * math.pi * d**3 / 6
    removed = summary.get("particles_removed", 0) or 0
    return mass * G / area, removed


PROFILE_THRESHOLDS = [0.1, 0.05, 0.01]


def profile_height(run, threshold):
    """Where bed_height_profile.csv (z, eps_s) last falls below `threshold` going up,
    linear between the slab centres (the bed_height diagnostic's rule at another threshold)."""
    h, c = read_csv(os.path.join(run, "bed_height_profile.csv"))
    if h is None or len(c) < 2 or not c[0]:
        return None
    z, phi = c[0], c[1]
    k = max((i for i, v in enumerate(phi) if v >= threshold), default=None)
    if k is None:
        return 0.0
    if k + 1 >= len(z):
        return z[-1]
    return z[k] + (z[k + 1] - z[k]) * (phi[k] - threshold) / (phi[k] - phi[k + 1])


def fmt(v, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if abs(v) >= 100:
        return f"{v:.1f}"
    return f"{v:.{digits}g}"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--run", action="append", required=True, metavar="LABEL=DIR",
                    help="a run folder by liquid content: dry, wet0.01, wet0.1, wet1")
    ap.add_argument("--bed", choices=["single", "double"], default="single")
    ap.add_argument("--out", default="docs/results/tang2017")
    args = ap.parse_args(argv[1:])

    runs = {}
    for r in args.run:
        if "=" not in r:
            sys.exit(f"tang2017_compare: --run {r}: expected LABEL=DIR")
        label, d = r.split("=", 1)
        if label not in ORDER:
            sys.exit(f"tang2017_compare: --run {r}: label must be one of {', '.join(ORDER)}")
        if not os.path.exists(os.path.join(d, "summary.json")):
            sys.exit(f"tang2017_compare: {d} holds no summary.json (not a finished run)")
        runs[label] = d
    labels = [l for l in ORDER if l in runs]
    summ = {}
    for l in labels:
        with open(os.path.join(runs[l], "summary.json")) as f:
            summ[l] = json.load(f)
    paper = PAPER[args.bed]
    os.makedirs(args.out, exist_ok=True)

    # ---- the table ----
    rows = [
        ("mean pressure drop [Pa]", "mean_dp", lambda s: obs(s, "pressure_drop", "mean_dp")),
        ("pressure-drop std [Pa]", None, lambda s: obs(s, "pressure_drop", "std_dp")),
        ("dominant frequency [Hz]", None, lambda s: obs(s, "pressure_drop", "dominant_frequency")),
        ("  (frequency resolution [Hz])", None, lambda s: obs(s, "pressure_drop", "frequency_resolution")),
        ("expanded bed height, mean of samples [m]", "bed_height", lambda s: obs(s, "bed_height", "mean")),
        ("expanded bed height, averaged profile [m]", "bed_height", lambda s: obs(s, "bed_height", "profile_height")),
        ("Lacey index, equilibrium [1]", "lacey", lambda s: obs(s, "lacey_mixing", "equilibrium_M")),
        ("circulation rate (Eq. 26) [kg/s]", None, lambda s: obs(s, "circulation_rate", "rate")),
        ("colliding particles, share [1]", None, lambda s: obs(s, "collisions", "share_any")),
        ("fountain height [m]", None, lambda s: obs(s, "spout", "fountain_height")),
        ("spout width at 50 mm [m]", None, lambda s: obs(s, "spout", "spout_width")),
        ("liquid-bridge / contact force, overall [1]", None, lambda s: obs(s, "force_ratio", "overall_ratio")),
        ("bridges per particle, mean [1]", None, lambda s: obs(s, "bridges", "mean_coordination")),
    ]
    lines = []
    head = "| quantity | " + " | ".join(f"paper {l}" for l in labels if any(l in paper[k] for k in paper)) \
        + " | " + " | ".join(f"ours {l}" for l in labels) + " | ours/paper |"
    paper_labels = [l for l in labels if any(l in paper[k] for k in paper)]
    lines.append(head)
    lines.append("|" + "---|" * (2 + len(paper_labels) + len(labels)))
    values = {}
    for name, pkey, get in rows:
        ours = {l: get(summ[l]) for l in labels}
        values[name] = ours
        if all(v is None for v in ours.values()):
            continue
        ppr = [paper.get(pkey, {}).get(l) if pkey else None for l in paper_labels]
        ratio = []
        for l in paper_labels:
            p = paper.get(pkey, {}).get(l) if pkey else None
            if p and ours.get(l) is not None:
                ratio.append(f"{l} {ours[l] / p:.2f}")
        lines.append(f"| {name} | " + " | ".join(fmt(v) for v in ppr) + " | "
                     + " | ".join(fmt(ours[l]) for l in labels) + " | " + (", ".join(ratio) or "–") + " |")
    # Tang's bed height reads the averaged solids-fraction profile (their Fig. 14) without
    # naming a threshold: the height where it last falls below each of a few thresholds.
    for th in PROFILE_THRESHOLDS:
        ours = {l: profile_height(runs[l], th) for l in labels}
        if all(v is None for v in ours.values()):
            continue
        ppr = [paper.get("bed_height", {}).get(l) for l in paper_labels]
        ratio = [f"{l} {ours[l] / p:.2f}" for l, p in zip(paper_labels, ppr) if p and ours.get(l) is not None]
        name = f"bed height, averaged profile below {th:g} [m]"
        values[name] = ours
        lines.append(f"| {name} | " + " | ".join(fmt(v) for v in ppr) + " | "
                     + " | ".join(fmt(ours[l]) for l in labels) + " | " + (", ".join(ratio) or "–") + " |")
    weight = {l: bed_weight(runs[l]) for l in labels}
    lines.append(f"| bed weight / cross-section N m g / A [Pa] | "
                 + " | ".join("1390" if args.bed == "single" else "2780" for _ in paper_labels) + " | "
                 + " | ".join(fmt(weight[l][0]) for l in labels) + " | – |")
    lines.append("| particles carried out of the domain | " + " | ".join("–" for _ in paper_labels) + " | "
                 + " | ".join(str(weight[l][1]) for l in labels) + " | – |")
    cost = []
    for l in labels:
        s = summ[l]
        sim_t = s.get("simulated_time") or (s.get("steps", 0) * s.get("time_step", {}).get("dt", 0))
        cost.append(f"{l}: {s.get('steps', 0)} steps, {fmt(s.get('wall_seconds'))} s wall, "
                    f"{fmt(s.get('particle_steps_per_second', 0) / 1e6, 3)} M particle-steps/s")
    # ---- trends the paper reports ----
    trends = []
    if "dry" in labels and len(labels) > 1:
        wet = [l for l in labels if l != "dry"]
        checks = [
            ("mean pressure drop falls with liquid", "mean pressure drop [Pa]", -1),
            ("pressure-drop fluctuation grows with liquid", "pressure-drop std [Pa]", +1),
            ("expanded bed height grows with liquid", "expanded bed height, mean of samples [m]", +1),
            ("bed height (profile below 0.05) grows with liquid", "bed height, averaged profile below 0.05 [m]", +1),
            ("Lacey equilibrium falls with liquid", "Lacey index, equilibrium [1]", -1),
            ("circulation rate falls with liquid", "circulation rate (Eq. 26) [kg/s]", -1),
        ]
        for text, name, sign in checks:
            v = values.get(name, {})
            if v.get("dry") is None:
                continue
            parts = []
            ok_all = True
            for l in wet:
                if v.get(l) is None:
                    continue
                if not v["dry"]:
                    parts.append(f"{l} {fmt(v[l])} (dry 0)")
                    ok_all = ok_all and v[l] * sign > 0
                    continue
                change = (v[l] - v["dry"]) / abs(v["dry"])
                ok_all = ok_all and change * sign > 0
                parts.append(f"{l} {change:+.1%}")
            if parts:
                trends.append(f"| {text} | {', '.join(parts)} | {'yes' if ok_all else 'no'} |")

    md = [f"<!-- written by tools/tang2017_compare.py; rerun it to regenerate -->",
          f"### {args.bed}-spout bed: paper against ours", "", *lines, "",
          "Runs: " + "; ".join(f"`{l}` = {runs[l]}" for l in labels) + ".", "",
          "Cost: " + "; ".join(cost) + ".", ""]
    if trends:
        md += ["| trend in the paper | ours (change against dry) | same sign |", "|---|---|---|", *trends, ""]
    with open(os.path.join(args.out, f"tang2017_{args.bed}.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))
    plots(args, runs, labels)
    return 0


def plots(args, runs, labels):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        print(f"tang2017_compare: no plots ({exc}); use /usr/bin/python3", file=sys.stderr)
        return
    pre = os.path.join(args.out, args.bed)

    def overlay(csv_name, xcol, ycol, fname, xlabel, ylabel, logy=False, select=None):
        fig, ax = plt.subplots(figsize=(7, 3.6))
        drawn = 0
        for l in labels:
            h, c = read_csv(os.path.join(runs[l], csv_name))
            if h is None:
                continue
            x, y = c[xcol], c[ycol]
            if select is not None:
                keep = [select(h, c, k) for k in range(len(x))]
                x = [v for v, k in zip(x, keep) if k]
                y = [v for v, k in zip(y, keep) if k]
            ax.plot(x, y, label=l, lw=0.8)
            drawn += 1
        if not drawn:
            plt.close(fig)
            return
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        if logy:
            ax.set_yscale("log")
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(pre + fname, dpi=110)
        plt.close(fig)

    # t >= 0.1 s: the impulsive start (tens of kPa in the first steps) would flatten the rest
    overlay("pressure_drop.csv", 0, 1, "_pressure_drop.png", "t [s] (from 0.1 s)", "pressure drop [Pa]",
            select=lambda h, c, k: c[0][k] >= 0.1)
    overlay("pressure_drop_spectrum.csv", 0, 1, "_spectrum.png", "f [Hz]", "PSD [Pa²/Hz]", logy=True,
            select=lambda h, c, k: 0 < c[0][k] <= 20)
    overlay("bed_height_profile.csv", 0, 1, "_bed_profile.png", "z [m]", "solids fraction [1]")
    overlay("lacey_mixing.csv", 0, 1, "_lacey.png", "t [s]", "Lacey index M [1]")
    # velocity profiles: one panel per height
    heights = set()
    data = {}
    for l in labels:
        h, c = read_csv(os.path.join(runs[l], "velocity_profiles_profile.csv"))
        if h is None:
            continue
        data[l] = c
        heights.update(round(z, 6) for z in c[0])
    if data:
        hs = sorted(heights)
        fig, axs = plt.subplots(1, len(hs), figsize=(4.5 * len(hs), 3.4), squeeze=False)
        for ax, z in zip(axs[0], hs):
            for l, c in data.items():
                pts = [(x, v) for zz, x, v in zip(c[0], c[1], c[2]) if round(zz, 6) == z and math.isfinite(v)]
                ax.plot([p[0] for p in pts], [p[1] for p in pts], label=l)
            ax.set_title(f"z = {z * 1000:.0f} mm")
            ax.set_xlabel("x [m]")
            ax.set_ylabel("mean v_z [m/s]")
            ax.grid(alpha=0.3)
            ax.legend()
        fig.tight_layout()
        fig.savefig(pre + "_velocity.png", dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
