#!/usr/bin/env python3
"""Minimum spouting velocity U_ms from a run whose inlet velocity is ramped up and down.

Reads RUN/pressure_drop.csv (the pressure_drop diagnostic: t [s], dp [Pa], ...) and the
inlet schedule from RUN/resolved.json (fluid.boundaries.<face>.patches[i].velocity =
{"ramp": [[t, v], ...]}), maps every sample to the inlet velocity at its time, splits the
record at the schedule's maximum into the ramp-up and ramp-down branches, and averages dp
in velocity bins on each branch (the spout fluctuates; the bin mean is the curve).

U_ms is read on the ramp-down branch, the usual definition (Mathur & Epstein 1974): going
down in velocity the bed spouts until the spout collapses; below that the bed is packed
and its pressure drop falls with the velocity along the packed-bed line. The collapse is
the peak of the decreasing-flow curve: U_ms is the upper edge of the velocity bin of the
largest binned dp (the collapse lies above that bin's packed samples), +- half a bin
width. jump = that peak minus the median bin above it (the spouting branch); the reading
is called clear when the peak is not an end bin of the ramp and the jump exceeds
--min-jump-sigma times the scatter of dp within the bins above it; otherwise clear =
false (no collapse within the ramp, or too noisy to tell).

Which patch: the ramped patch with the largest maximum velocity (the spout), or
--face FACE --patch I. The velocity reported is that patch's superficial velocity.

Writes RUN/ums.json (U_ms and how it was read) and RUN/ums.png (dp against the inlet
velocity, both branches, the bins and U_ms), or --out DIR. Exit 2 on bad input with the
reason.

  tools/ums_from_ramp.py out/thin_pdms_dry [--bins 24] [--skip 0.2]
"""
import argparse
import json
import os
import sys

import numpy as np


def fail(msg):
    print("ums_from_ramp: " + msg, file=sys.stderr)
    sys.exit(2)


def read_csv(path):
    try:
        with open(path) as f:
            header = f.readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError) as e:
        fail(f"cannot read {path}: {e}")
    cols = {}
    for i, h in enumerate(header):
        cols[h.split(" [")[0].strip()] = data[:, i] if data.size else np.array([])
    for need in ("t", "dp"):
        if need not in cols:
            fail(f"{path}: no column '{need}' (header: {','.join(header)})")
    return cols["t"], cols["dp"]


def find_ramp(resolved, face, patch):
    try:
        bnd = resolved["fluid"]["boundaries"]
    except (KeyError, TypeError):
        fail("resolved.json has no fluid.boundaries: not a gas scene")
    found = []
    for fname, fj in bnd.items():
        if not isinstance(fj, dict):
            continue
        for i, pj in enumerate(fj.get("patches", [])):
            v = pj.get("velocity")
            if isinstance(v, dict) and "ramp" in v:
                found.append((fname, i, np.array(v["ramp"], dtype=float)))
    if face is not None:
        found = [f for f in found if f[0] == face and (patch is None or f[1] == patch)]
        if not found:
            fail(f"no ramped patch at fluid.boundaries.{face}" + (f".patches[{patch}]" if patch is not None else ""))
    if not found:
        fail("no inlet of resolved.json has a velocity schedule {\"ramp\": ...}")
    return max(found, key=lambda f: f[2][:, 1].max())


def binned(v, dp, edges):
    idx = np.clip(np.digitize(v, edges) - 1, 0, len(edges) - 2)
    mean = np.full(len(edges) - 1, np.nan)
    std = np.full(len(edges) - 1, np.nan)
    count = np.zeros(len(edges) - 1, dtype=int)
    for b in range(len(edges) - 1):
        sel = dp[idx == b]
        count[b] = sel.size
        if sel.size:
            mean[b] = sel.mean()
            std[b] = sel.std(ddof=1) if sel.size > 1 else 0.0
    return mean, std, count


def analyse(t, dp, ramp, bins, skip, min_jump_sigma):
    t_peak = ramp[np.argmax(ramp[:, 1]), 0]
    t_end = ramp[-1, 0]
    v = np.interp(t, ramp[:, 0], ramp[:, 1])
    keep = t >= skip
    up = keep & (t <= t_peak)
    down = keep & (t >= t_peak) & (t <= t_end)
    if down.sum() < 2 * bins:
        fail(f"only {int(down.sum())} samples on the ramp-down branch (t in [{t_peak:g}, {t_end:g}] s) "
             f"for {bins} bins: run longer or sample the pressure drop more often")
    vmin, vmax = v[down].min(), v[down].max()
    if not vmax > vmin:
        fail("the ramp-down branch has one velocity only: the schedule does not go down")
    edges = np.linspace(vmin, vmax, bins + 1)
    centres = 0.5 * (edges[:-1] + edges[1:])
    m_down, s_down, n_down = binned(v[down], dp[down], edges)
    m_up, _, _ = binned(v[up], dp[up], edges) if up.any() else (np.full(bins, np.nan), None, None)
    # the spout collapses where the decreasing-flow curve peaks: below it the packed bed's
    # dp falls with the velocity, above it the spouting bed's dp is lower (a plateau, or
    # falling further as the jet's momentum lowers the static pressure near the inlet)
    if not np.isfinite(m_down).any():
        fail("too few filled velocity bins on the ramp-down branch")
    b = int(np.nanargmax(m_down))
    u_ms = float(edges[b + 1])  # the collapse lies above the packed samples of the peak bin
    above = m_down[b + 1:]
    plateau = float(np.nanmedian(above)) if np.isfinite(above).any() else float("nan")
    scatter = float(np.nanmean(s_down[b + 1:])) if np.isfinite(s_down[b + 1:]).any() else 0.0
    jump = float(m_down[b] - plateau) if np.isfinite(plateau) else 0.0
    interior = 0 < b < bins - 1  # a peak at either end: no collapse inside the ramp
    clear = bool(interior and jump > min_jump_sigma * scatter and jump > 0)
    return {
        "U_ms": u_ms,
        "U_ms_uncertainty": float(0.5 * (edges[1] - edges[0])),
        "jump": jump,
        "scatter_above": scatter,
        "clear": clear,
        "dp_spouting": plateau,
        "dp_peak": float(m_down[b]),
        "t_peak": float(t_peak),
        "t_end": float(t_end),
        "samples_down": int(down.sum()),
        "samples_up": int(up.sum()),
        "bins": bins,
        "bin_centres": centres.tolist(),
        "dp_down": [None if not np.isfinite(x) else float(x) for x in m_down],
        "dp_up": [None if not np.isfinite(x) else float(x) for x in m_up],
        "count_down": n_down.tolist(),
    }, v, up, down


def plot(path, v, dp, up, down, res, label):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(v[up], dp[up], ".", ms=2, color="tab:blue", alpha=0.35, label="ramp up (samples)")
    ax.plot(v[down], dp[down], ".", ms=2, color="tab:red", alpha=0.35, label="ramp down (samples)")
    c = np.array(res["bin_centres"])
    ax.plot(c, [np.nan if x is None else x for x in res["dp_up"]], "-o", ms=3, color="tab:blue", label="ramp up (bin mean)")
    ax.plot(c, [np.nan if x is None else x for x in res["dp_down"]], "-o", ms=3, color="tab:red", label="ramp down (bin mean)")
    ax.axvline(res["U_ms"], color="k", ls="--",
               label=f"U_ms = {res['U_ms']:.3g} ± {res['U_ms_uncertainty']:.2g} m/s" + ("" if res["clear"] else " (no clear jump)"))
    ax.set_xlabel("inlet velocity [m/s] (" + label + ")")
    ax.set_ylabel("pressure drop dp [Pa]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="run folder (pressure_drop.csv and resolved.json)")
    ap.add_argument("--pressure", default="pressure_drop.csv", help="CSV below RUN (default pressure_drop.csv)")
    ap.add_argument("--face", help="face of the ramped inlet (default: the fastest ramped patch)")
    ap.add_argument("--patch", type=int, help="patch index on --face")
    ap.add_argument("--bins", type=int, default=24, help="velocity bins on each branch (default 24)")
    ap.add_argument("--skip", type=float, default=0.0, help="ignore samples before this time (s): settling")
    ap.add_argument("--min-jump-sigma", type=float, default=2.0,
                    help="a jump is clear above this many bin standard deviations of the spouting branch (default 2)")
    ap.add_argument("--out", help="folder for ums.json and ums.png (default RUN)")
    a = ap.parse_args()
    if a.bins < 3:
        fail("--bins must be >= 3")
    try:
        with open(os.path.join(a.run, "resolved.json")) as f:
            resolved = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"cannot read {a.run}/resolved.json: {e}")
    face, index, ramp = find_ramp(resolved, a.face, a.patch)
    t, dp = read_csv(os.path.join(a.run, a.pressure))
    res, v, up, down = analyse(t, dp, ramp, a.bins, a.skip, a.min_jump_sigma)
    res["patch"] = f"fluid.boundaries.{face}.patches[{index}]"
    res["ramp"] = ramp.tolist()
    out = a.out or a.run
    os.makedirs(out, exist_ok=True)
    tmp = os.path.join(out, "ums.json.tmp")
    with open(tmp, "w") as f:
        json.dump(res, f, indent=1)
    os.replace(tmp, os.path.join(out, "ums.json"))
    plot(os.path.join(out, "ums.png"), v, dp, up, down, res, res["patch"])
    print(f"U_ms = {res['U_ms']:.4g} +- {res['U_ms_uncertainty']:.2g} m/s ({res['patch']}, peak dp {res['dp_peak']:.4g} Pa, "
          f"jump {res['jump']:.4g} Pa over the spouting branch's {res['dp_spouting']:.4g} Pa, {'clear' if res['clear'] else 'NOT clear'})")


if __name__ == "__main__":
    main()
