#!/usr/bin/env python3
"""Plot the energy budget written by the `energy` analysis model.

Usage: plot_energy.py OUTDIR|energy.csv [--show]

Reads OUTDIR/energy.csv (columns t,kinetic,rotational,potential,elastic,total,dissipated;
t in s, energies in J) and writes energy.png next to it: the left panel shows every
term against time, the right one the relative drift of the total,
(total - total_0) / |total_0|, which is the conservation check of an undamped run.
"""
import csv
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as exc:  # pragma: no cover - depends on the machine
    sys.exit(f"plot_energy: cannot import matplotlib ({exc}) with {sys.executable}; install "
             "python3-matplotlib (tools/debian-packages.txt) and use the system python3")

COLUMNS = ["t", "kinetic", "rotational", "potential", "elastic", "total", "dissipated"]


def read_columns(path, expected):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0] != expected:
        sys.exit(f"{path}: expected the header {','.join(expected)}, got "
                 f"{','.join(rows[0]) if rows else 'an empty file'}")
    data = {name: [] for name in expected}
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(expected):
            sys.exit(f"{path}:{n}: expected {len(expected)} values, got {len(row)}")
        for name, cell in zip(expected, row):
            data[name].append(float(cell))
    return data


def resolve(arg, default_name):
    path = os.path.join(arg, default_name) if os.path.isdir(arg) else arg
    if not os.path.isfile(path):
        sys.exit(f"no {default_name} at {path} (is this a run folder with that analysis?)")
    return path


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    path = resolve(argv[1], "energy.csv")
    d = read_columns(path, COLUMNS)
    t = d["t"]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for name in COLUMNS[1:]:
        ax.plot(t, d[name], label=name, lw=2.0 if name == "total" else 1.2)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("energy (J)")
    ax.set_title("energy budget")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    if t:
        total0 = d["total"][0]
        scale = abs(total0) if total0 != 0 else 1.0
        ax2.plot(t, [(e - total0) / scale for e in d["total"]], color="k")
    ax2.set_xlabel("t (s)")
    ax2.set_ylabel("(total - total$_0$) / |total$_0$|")
    ax2.set_title("relative drift of the total")
    ax2.grid(alpha=0.3)
    png = os.path.splitext(path)[0] + ".png"
    fig.savefig(png, dpi=120)
    print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
