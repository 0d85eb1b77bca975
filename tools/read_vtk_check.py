#!/usr/bin/env python3
"""Read wetbed particle snapshots with the real VTK reader and report what it saw.

Usage: read_vtk_check.py FILE.vtp|FILE.pvd

Prints one JSON object on stdout. For a .vtp:
  {"file": ..., "points": N, "verts": N, "bounds": [xmin, xmax, ymin, ymax, zmin, zmax],
   "time": TimeValue or null,
   "arrays": {NAME: {"type": "unsigned long", "components": C, "tuples": N,
                     "range": [min, max] of component 0,
                     "magnitude_range": [min, max] of |vector| (3 components only),
                     "first": [components of tuple 0]}},
   "first_point": [x, y, z] of point 0}
For a .pvd, the collection is parsed (VTK has no PVD reader outside ParaView) and every
listed data set is read with vtkXMLPolyDataReader:
  {"file": ..., "datasets": [{"timestep": t, "file": ..., ...as for a .vtp...}]}

Exit status: 0 on success, 1 when VTK reports an error or a file is missing, 2 on bad
usage, 3 when the vtk Python module is not installed (Debian: python3-vtk9).
"""
import json
import os
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.vtkCommonCore import vtkCommand
except ImportError as exc:  # pragma: no cover - depends on the machine
    print(f"read_vtk_check: cannot import vtk ({exc}) with {sys.executable}; install "
          "python3-vtk9 (tools/debian-packages.txt) and use the system python3",
          file=sys.stderr)
    sys.exit(3)


class ErrorObserver:
    """Collects VTK error and warning events (VTK only prints them otherwise)."""

    def __init__(self):
        self.messages = []

    def __call__(self, obj, event, calldata=None):
        self.messages.append(f"{event}")


def read_vtp(path):
    if not os.path.isfile(path):
        raise RuntimeError(f"{path}: no such file")
    reader = vtkXMLPolyDataReader()
    errors = ErrorObserver()
    reader.AddObserver(vtkCommand.ErrorEvent, errors)
    reader.AddObserver(vtkCommand.WarningEvent, errors)
    reader.GetExecutive().AddObserver(vtkCommand.ErrorEvent, errors)
    reader.SetFileName(path)
    reader.Update()
    if errors.messages or reader.GetErrorCode() != 0:
        raise RuntimeError(f"{path}: VTK reported {errors.messages or reader.GetErrorCode()}")
    poly = reader.GetOutput()
    out = {
        "file": path,
        "points": poly.GetNumberOfPoints(),
        "verts": poly.GetNumberOfVerts(),
        "bounds": list(poly.GetBounds()) if poly.GetNumberOfPoints() else None,
        "time": None,
        "arrays": {},
    }
    if poly.GetNumberOfPoints():
        out["first_point"] = list(poly.GetPoint(0))
    fd = poly.GetFieldData()
    tv = fd.GetArray("TimeValue") if fd else None
    if tv is not None and tv.GetNumberOfTuples() > 0:
        out["time"] = tv.GetTuple1(0)
    pd = poly.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        arr = pd.GetArray(i)
        info = {
            "type": arr.GetDataTypeAsString(),
            "components": arr.GetNumberOfComponents(),
            "tuples": arr.GetNumberOfTuples(),
            "range": list(arr.GetRange(0)) if arr.GetNumberOfTuples() else None,
        }
        if arr.GetNumberOfTuples():
            info["first"] = list(arr.GetTuple(0))
            if arr.GetNumberOfComponents() == 3:
                info["magnitude_range"] = list(arr.GetRange(-1))
        out["arrays"][arr.GetName()] = info
    return out


def read_pvd(path):
    root = ET.parse(path).getroot()
    if root.get("type") != "Collection":
        raise RuntimeError(f"{path}: not a VTK Collection file")
    base = os.path.dirname(os.path.abspath(path))
    sets = []
    for ds in root.iter("DataSet"):
        rec = read_vtp(os.path.join(base, ds.get("file")))
        rec["timestep"] = float(ds.get("timestep"))
        rec["file"] = ds.get("file")
        sets.append(rec)
    return {"file": path, "datasets": sets}


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    path = argv[1]
    try:
        result = read_pvd(path) if path.endswith(".pvd") else read_vtp(path)
    except (RuntimeError, ET.ParseError, OSError) as exc:
        print(f"read_vtk_check: {exc}", file=sys.stderr)
        return 1
    json.dump(result, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
