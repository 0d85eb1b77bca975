"""What tools/read_vtk_check.py and tools/read_vtr_check.py share: importing VTK with a
clear message, reading one file with a VTK XML reader that turns VTK's error and warning
events into an exception, the TimeValue field, and the command-line wrapper (one JSON
object on stdout; exit 0 ok, 1 VTK error or missing file, 2 bad usage, 3 no vtk module).
"""
import json
import os
import sys


def import_vtk(tool, reader_name):
    """The VTK XML reader class `reader_name` and vtkCommand; exits 3 without VTK."""
    try:
        from vtkmodules import vtkIOXML
        from vtkmodules.vtkCommonCore import vtkCommand
    except ImportError as exc:  # pragma: no cover - depends on the machine
        print(f"{tool}: cannot import vtk ({exc}) with {sys.executable}; install "
              "python3-vtk9 (tools/debian-packages.txt) and use the system python3",
              file=sys.stderr)
        sys.exit(3)
    return getattr(vtkIOXML, reader_name), vtkCommand


def read_checked(reader_class, vtk_command, path):
    """The reader's output for `path`; RuntimeError when the file is missing or VTK
    reports an error or a warning (VTK only prints them otherwise)."""
    if not os.path.isfile(path):
        raise RuntimeError(f"{path}: no such file")
    messages = []
    reader = reader_class()
    for obj in (reader, reader.GetExecutive()):
        obj.AddObserver(vtk_command.ErrorEvent, lambda o, e, *a: messages.append(e))
    reader.AddObserver(vtk_command.WarningEvent, lambda o, e, *a: messages.append(e))
    reader.SetFileName(path)
    reader.Update()
    if messages or reader.GetErrorCode() != 0:
        raise RuntimeError(f"{path}: VTK reported {messages or reader.GetErrorCode()}")
    return reader.GetOutput()


def time_value(data):
    """The TimeValue field of a data set, or None."""
    fd = data.GetFieldData()
    tv = fd.GetArray("TimeValue") if fd else None
    return tv.GetTuple1(0) if tv is not None and tv.GetNumberOfTuples() else None


def main(argv, tool, doc, read, errors=(RuntimeError, OSError)):
    """Runs read(path) and prints its result as one JSON line; the exit status."""
    if len(argv) != 2:
        print(doc, file=sys.stderr)
        return 2
    try:
        result = read(argv[1])
    except errors as exc:
        print(f"{tool}: {exc}", file=sys.stderr)
        return 1
    json.dump(result, sys.stdout)
    sys.stdout.write("\n")
    return 0
