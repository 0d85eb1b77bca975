#!/usr/bin/python3
"""Turn the last particle snapshot of a run into a scene that starts from it.

    tools/state_to_scene.py RUN_DIR BASE_SCENE OUT_SCENE [--gaussian-velocity SIGMA [--seed N]]

Reads RUN_DIR/vtk/particles.pvd (the `vtk` analysis plugin's collection), takes its last
.vtp file (binary appended raw, UInt64 headers, as wetbed writes it), and writes
OUT_SCENE: BASE_SCENE with its particle sets replaced by one `list` set holding every
particle's position, velocity, angular velocity and diameter (set 0's material). Used by
bench/run_bench.sh to settle the reference bed once and time the settled state after.

--gaussian-velocity SIGMA replaces every particle's velocity by random Gaussian components
of standard deviation SIGMA (m/s), mean zero, from a generator seeded with --seed (default
15485863): the protocol of the peer decks (../shared/bench/peers/lig_agitate.in, `velocity
all set` with normal(0, 0.3)) that starts the agitated bed from the settled one. Angular
velocities are kept.
"""
import argparse
import json
import re
import struct
import sys
from pathlib import Path

import numpy as np

TYPES = {"Float64": np.float64, "Float32": np.float32, "UInt64": np.uint64, "Int32": np.int32,
         "Int64": np.int64, "UInt8": np.uint8}


def read_vtp(path):
    raw = Path(path).read_bytes()
    head, _, rest = raw.partition(b"<AppendedData encoding=\"raw\">")
    blob = rest[rest.index(b"_") + 1:]
    text = head.decode()
    arrays = {}
    for m in re.finditer(r"<DataArray ([^>]*)/>", text):
        attrs = dict(re.findall(r'(\w+)="([^"]*)"', m.group(1)))
        off = int(attrs["offset"])
        nbytes = struct.unpack_from("<Q", blob, off)[0]
        data = np.frombuffer(blob, dtype=TYPES[attrs["type"]], count=nbytes // np.dtype(TYPES[attrs["type"]]).itemsize,
                             offset=off + 8)
        comps = int(attrs.get("NumberOfComponents", "1"))
        arrays[attrs.get("Name", "Points")] = data.reshape(-1, comps) if comps > 1 else data
    return arrays


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="run folder with vtk/particles.pvd")
    ap.add_argument("base", help="scene whose particle sets are replaced")
    ap.add_argument("out", help="scene file to write")
    ap.add_argument("--gaussian-velocity", type=float, metavar="SIGMA",
                    help="set every velocity component to N(0, SIGMA^2) (m/s)")
    ap.add_argument("--seed", type=int, default=15485863, help="seed of --gaussian-velocity")
    args = ap.parse_args()
    run, base, out = args.run, args.base, args.out
    pvd = Path(run) / "vtk" / "particles.pvd"
    files = re.findall(r'file="([^"]+)"', pvd.read_text())
    a = read_vtp(pvd.parent / files[-1])
    order = np.argsort(a["id"])
    scene = json.loads(Path(base).read_text())
    material = scene["particles"][0]["material"]
    r6 = lambda v: [[float(x) for x in row] for row in v[order]]
    velocities = a["velocity"]
    note = ""
    if args.gaussian_velocity is not None:
        if not args.gaussian_velocity >= 0:
            sys.exit(f"state_to_scene: --gaussian-velocity must be >= 0, got {args.gaussian_velocity}")
        rng = np.random.default_rng(args.seed)
        # drawn in id order, so the same particles get the same velocities on every run
        velocities = np.empty_like(velocities, dtype=np.float64)
        velocities[order] = rng.normal(0.0, args.gaussian_velocity, size=(len(order), 3))
        note = f", Gaussian velocities sigma = {args.gaussian_velocity} m/s seed {args.seed}"
    scene["particles"] = [{
        "material": material, "insert": "list",
        "positions": r6(a["Points"]), "velocities": r6(velocities),
        "angular_velocities": r6(a["angular_velocity"]),
        "diameters": [float(2 * r) for r in a["radius"][order]]}]
    scene["description"] = (scene.get("description", "") +
                            f" [state from {files[-1]} of {run}{note}]")
    tmp = Path(out).with_suffix(".tmp")
    tmp.write_text(json.dumps(scene))
    tmp.replace(out)
    print(f"{out}: {len(order)} particles from {pvd.parent / files[-1]}{note}")


if __name__ == "__main__":
    main()
