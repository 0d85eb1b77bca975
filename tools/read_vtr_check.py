#!/usr/bin/env python3
"""Read a wetbed grid file (.vtr, VTK XML RectilinearGrid) with the real VTK reader.

Usage: read_vtr_check.py FILE.vtr

Prints one JSON object on stdout:
  {"file": ..., "dimensions": [nx+1, ny+1, nz+1] (points), "cells": N,
   "bounds": [xmin, xmax, ymin, ymax, zmin, zmax], "time": TimeValue or null,
   "cell_arrays": {NAME: {"type": ..., "components": C, "tuples": N,
                          "values": [[components of cell 0], ...]}},
   "point_arrays": {... the same for point data ...}}
Cells are listed in VTK's order (x fastest), the order of wetbed's grids.

Exit status: 0 on success, 1 when VTK reports an error or the file is missing, 2 on bad
usage, 3 when the vtk Python module is not installed (Debian: python3-vtk9).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vtk_check_common as vc  # noqa: E402

Reader, Command = vc.import_vtk("read_vtr_check", "vtkXMLRectilinearGridReader")


def arrays(data):
    out = {}
    for i in range(data.GetNumberOfArrays()):
        arr = data.GetArray(i)
        out[arr.GetName()] = {
            "type": arr.GetDataTypeAsString(),
            "components": arr.GetNumberOfComponents(),
            "tuples": arr.GetNumberOfTuples(),
            "values": [list(arr.GetTuple(t)) for t in range(arr.GetNumberOfTuples())],
        }
    return out


def read_vtr(path):
    grid = vc.read_checked(Reader, Command, path)
    return {
        "file": path,
        "dimensions": list(grid.GetDimensions()),
        "cells": grid.GetNumberOfCells(),
        "bounds": list(grid.GetBounds()),
        "time": vc.time_value(grid),
        "cell_arrays": arrays(grid.GetCellData()),
        "point_arrays": arrays(grid.GetPointData()),
    }


if __name__ == "__main__":
    sys.exit(vc.main(sys.argv, "read_vtr_check", __doc__, read_vtr))
