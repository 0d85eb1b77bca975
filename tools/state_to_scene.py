#!/usr/bin/python3
"""Turn the last particle snapshot of a run into a scene that starts from it.

    tools/state_to_scene.py RUN_DIR BASE_SCENE OUT_SCENE

Reads RUN_DIR/vtk/particles.pvd (the `vtk` analysis plugin's collection), takes its last
.vtp file (binary appended raw, UInt64 headers, as wetbed writes it), and writes
OUT_SCENE: BASE_SCENE with its particle sets replaced by one `list` set holding every
particle's position, velocity, angular velocity and diameter (set 0's material). Used by
bench/run_bench.sh to settle the reference bed once and time the settled state after.
"""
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
    run, base, out = sys.argv[1:4]
    pvd = Path(run) / "vtk" / "particles.pvd"
    files = re.findall(r'file="([^"]+)"', pvd.read_text())
    a = read_vtp(pvd.parent / files[-1])
    order = np.argsort(a["id"])
    scene = json.loads(Path(base).read_text())
    material = scene["particles"][0]["material"]
    r6 = lambda v: [[float(x) for x in row] for row in v[order]]
    scene["particles"] = [{
        "material": material, "insert": "list",
        "positions": r6(a["Points"]), "velocities": r6(a["velocity"]),
        "angular_velocities": r6(a["angular_velocity"]),
        "diameters": [float(2 * r) for r in a["radius"][order]]}]
    scene["description"] = (scene.get("description", "") +
                            f" [state from {files[-1]} of {run}]")
    tmp = Path(out).with_suffix(".tmp")
    tmp.write_text(json.dumps(scene))
    tmp.replace(out)
    print(f"{out}: {len(order)} particles from {pvd.parent / files[-1]}")


if __name__ == "__main__":
    main()
