# Reads every frame of a distributed run's particles.pvd with VTK's parallel reader
# (vtkXMLPUnstructuredGridReader): each .pvtu must hold every particle once (ids 0..n-1) and one
# piece per rank. Usage: read_pvtu.py RUN_DIR RANKS
import json
import os
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

run, ranks = sys.argv[1], int(sys.argv[2])
n = json.load(open(os.path.join(run, "summary.json")))["particles"]
frames = [d.get("file") for d in ET.parse(os.path.join(run, "particles.pvd")).iter("DataSet")]
if not frames:
    sys.exit(f"FAIL: {run}/particles.pvd lists no frame")
for f in frames:
    if ranks > 1 and not f.endswith(".pvtu"):
        sys.exit(f"FAIL: {run}/particles.pvd lists {f}, not a .pvtu")
    r = vtk.vtkXMLPUnstructuredGridReader() if f.endswith(".pvtu") else vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(run, f))
    r.Update()
    g = r.GetOutput()
    ids = sorted(vtk_to_numpy(g.GetPointData().GetArray("id")).tolist())
    if g.GetNumberOfPoints() != n or ids != list(range(n)):
        sys.exit(f"FAIL: {run}/{f}: {g.GetNumberOfPoints()} points, expected ids 0..{n - 1}")
    if f.endswith(".pvtu") and r.GetNumberOfPieces() != ranks:
        sys.exit(f"FAIL: {run}/{f}: {r.GetNumberOfPieces()} pieces, expected {ranks}")
print(f"{run}: {len(frames)} frames of {n} particles read back")
