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
import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vtk_check_common as vc  # noqa: E402

Reader, Command = vc.import_vtk("read_vtk_check", "vtkXMLPolyDataReader")


def read_vtp(path):
    poly = vc.read_checked(Reader, Command, path)
    out = {
        "file": path,
        "points": poly.GetNumberOfPoints(),
        "verts": poly.GetNumberOfVerts(),
        "bounds": list(poly.GetBounds()) if poly.GetNumberOfPoints() else None,
        "time": vc.time_value(poly),
        "arrays": {},
    }
    if poly.GetNumberOfPoints():
        out["first_point"] = list(poly.GetPoint(0))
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


def read_any(path):
    return read_pvd(path) if path.endswith(".pvd") else read_vtp(path)


if __name__ == "__main__":
    sys.exit(vc.main(sys.argv, "read_vtk_check", __doc__, read_any,
                     (RuntimeError, ET.ParseError, OSError)))
