#!/usr/bin/python3
"""Turn a LAMMPS/LIGGGHTS data file (atom_style sphere) into a wetbed scene.

    tools/lammps_data_to_scene.py DATA BASE_SCENE OUT_SCENE

Reads the "Atoms" section (id type diameter density x y z ...) and the "Velocities"
section (id vx vy vz wx wy wz) and writes OUT_SCENE: BASE_SCENE with its particle sets
replaced by one `list` set (set 0's material; per-particle diameters), in id order. Used
by bench/run_bench.sh so that wetbed, LIGGGHTS and LAMMPS time the very same state
(`run_peers.sh time` starts both peers from the LIGGGHTS-prepared data files). Pair
history (tangential springs) is not part of a data file: every code starts without it.
"""
import json
import sys
from pathlib import Path


def sections(lines):
    out, name = {}, None
    for raw in lines:
        line = raw.split("#")[0].strip()
        if not line:
            continue
        if line in ("Atoms", "Velocities"):
            name = line
            out[name] = []
        elif line[0].isalpha():
            name = None
        elif name:
            out[name].append(line.split())
    return out


def main():
    data, base, out = sys.argv[1:4]
    sec = sections(Path(data).read_text().splitlines())
    atoms = {int(r[0]): r for r in sec["Atoms"]}
    vel = {int(r[0]): [float(v) for v in r[1:7]] for r in sec.get("Velocities", [])}
    ids = sorted(atoms)
    scene = json.loads(Path(base).read_text())
    material = scene["particles"][0]["material"]
    scene["particles"] = [{
        "material": material, "insert": "list",
        "positions": [[float(v) for v in atoms[i][4:7]] for i in ids],
        "velocities": [vel.get(i, [0.0] * 6)[0:3] for i in ids],
        "angular_velocities": [vel.get(i, [0.0] * 6)[3:6] for i in ids],
        "diameters": [float(atoms[i][2]) for i in ids]}]
    scene["description"] = scene.get("description", "") + f" [state from {data}]"
    tmp = Path(str(out) + ".tmp")
    tmp.write_text(json.dumps(scene))
    tmp.replace(out)
    print(f"{out}: {len(ids)} particles from {data}")


if __name__ == "__main__":
    main()
