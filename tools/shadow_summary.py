#!/usr/bin/env python3
"""Markdown tables of the shadow closures of wetbed run folders (effects.shadow), and
their ratio maps as PNGs.

Usage: shadow_summary.py [--png DIR] [--min-samples N] RUN_DIR...

Per run: the overall ratios of each shadow model (summary.json observables.shadow), then
per shadow model the bins of its CSV (shadow_drag_<model>.csv: eps x Re;
shadow_cohesion_<model>.csv: S/R x V/R^3) with their samples and mean ratio (bins with at least N samples, default 1000). --png DIR
draws each CSV's ratio map (tools/wetbed_plots.py) into DIR/<run>_<csv>.png.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wetbed_plots as wp  # noqa: E402


def fmt(v):
    if v is None or v != v:
        return "–"
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def run_tables(folder, min_samples):
    name = os.path.basename(os.path.normpath(folder))
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    sh = summary.get("observables", {}).get("shadow", {})
    out = [f"### {name}", ""]
    wall = summary.get("wall_seconds")
    stage = summary.get("stages", {}).get("shadow", {})
    out.append(f"simulated {fmt(summary.get('simulated_time'))} s in {fmt(wall)} s wall; "
               f"stage shadow {fmt(stage.get('seconds'))} s ({fmt(stage.get('share'))} of the run)")
    out.append("")
    for kind in ("drag", "cohesion"):
        models = sh.get(kind, {})
        if not models:
            continue
        keys = [k for k in next(iter(models.values())).keys()]
        out.append(f"| {kind} shadow | " + " | ".join(keys) + " |")
        out.append("|---" * (len(keys) + 1) + "|")
        for m, o in models.items():
            out.append(f"| {m} | " + " | ".join(fmt(o[k]) for k in keys) + " |")
        out.append("")
        x, y = ("eps", "re") if kind == "drag" else ("gap", "volume")
        for m in models:
            t = wp.Table(os.path.join(folder, f"shadow_{kind}_{m}.csv"))
            out.append(f"{m} / driving by bin ({x} x {y}; bins with >= {min_samples} samples):")
            out.append("")
            out.append(f"| {x} | {y} | samples | mean ratio | force ratio |")
            out.append("|---|---|---|---|---|")
            for i in range(len(t.rows)):
                if t.col("samples")[i] < min_samples:
                    continue
                out.append(f"| {t.col(x + '_lo')[i]:.3g}–{t.col(x + '_hi')[i]:.3g} | "
                           f"{t.col(y + '_lo')[i]:.3g}–{t.col(y + '_hi')[i]:.3g} | "
                           f"{t.col('samples')[i]:.0f} | {fmt(t.col('mean_ratio')[i])} | "
                           f"{fmt(t.col('force_ratio')[i])} |")
            out.append("")
    return out


def main(argv):
    png, min_samples = None, 1000
    while len(argv) > 2 and argv[1] in ("--png", "--min-samples"):
        if argv[1] == "--png":
            png = argv[2]
        else:
            min_samples = float(argv[2])
        argv = [argv[0]] + argv[3:]
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    for folder in argv[1:]:
        print("\n".join(run_tables(folder, min_samples)))
        if png:
            os.makedirs(png, exist_ok=True)
            name = os.path.basename(os.path.normpath(folder))
            for csv in sorted(os.listdir(folder)):
                if csv.startswith("shadow_") and csv.endswith(".csv"):
                    wp.render(csv, [(name, wp.Table(os.path.join(folder, csv)))],
                              os.path.join(png, f"{name}_{csv[:-4]}.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
