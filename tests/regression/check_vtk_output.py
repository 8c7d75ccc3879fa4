#!/usr/bin/python3
"""Runs a case with VTK output and reads the .vtp files back with VTK's own XML reader:
the particle count and the point-data fields must be there with the right shapes, and the
.pvd index must list every snapshot."""

import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy


def main():
    talus, case, out = sys.argv[1:4]
    shutil.rmtree(out, ignore_errors=True)  # a run is refused a folder with another's results
    subprocess.run([talus, "run", case, "--out", out, "--quiet",
                    "--set", "simulation.end_time=0.01", "--set", "output.vtk.every=200"],
                   check=True)
    pvd = ET.parse(os.path.join(out, "particles.pvd")).getroot()
    files = [d.get("file") for d in pvd.iter("DataSet")]
    assert len(files) == 6, f"expected snapshots at steps 0, 200, ..., 1000, got {files}"
    times = [float(d.get("timestep")) for d in pvd.iter("DataSet")]
    assert abs(times[-1] - 0.01) < 1e-12, times

    for f in files:
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(os.path.join(out, f))
        reader.Update()
        data = reader.GetOutput()
        assert data.GetNumberOfPoints() == 5, (f, data.GetNumberOfPoints())
        assert data.GetNumberOfVerts() == 5, (f, data.GetNumberOfVerts())
        pd = data.GetPointData()
        for name, comps in [("radius", 1), ("velocity", 3), ("angular_velocity", 3),
                            ("species", 1), ("id", 1)]:
            arr = pd.GetArray(name)
            assert arr is not None, f"{f}: no point data '{name}'"
            assert arr.GetNumberOfComponents() == comps, (name, arr.GetNumberOfComponents())
            assert arr.GetNumberOfTuples() == 5, name
        radius = vtk_to_numpy(pd.GetArray("radius"))
        assert sorted(set(radius.round(6))) == [0.001, 0.0015], radius
        species = vtk_to_numpy(pd.GetArray("species"))
        assert sorted(set(species)) == [0, 1], species

    # Bead 0 starts at rest at z = 0.05 and falls freely: z = 0.05 - g t^2 / 2 at t = 0.01 s.
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(out, files[-1]))
    reader.Update()
    pts = vtk_to_numpy(reader.GetOutput().GetPoints().GetData())
    ids = vtk_to_numpy(reader.GetOutput().GetPointData().GetArray("id"))
    z0 = pts[list(ids).index(0)][2]
    expect = 0.05 - 0.5 * 9.81 * 0.01 ** 2
    assert abs(z0 - expect) < 1e-9, (z0, expect)
    print(f"read {len(files)} snapshots of 5 particles with VTK {reader.GetClassName()}: ok")

    # The same run in text: every array the same numbers (the binary ones to the last bit, the
    # text ones to its 9 digits); `fixed` is 0 for all five.
    ascii_out = out + "-ascii"
    shutil.rmtree(ascii_out, ignore_errors=True)
    subprocess.run([talus, "run", case, "--out", ascii_out, "--quiet",
                    "--set", "simulation.end_time=0.01", "--set", "output.vtk.every=200",
                    "--set", 'output.vtk.format="ascii"', "--set", 'output.trajectory.particles="all"'],
                   check=True)
    assert "format=\"binary\"" in open(os.path.join(out, files[-1])).read()
    assert "format=\"ascii\"" in open(os.path.join(ascii_out, files[-1])).read()
    arrays = {}
    for folder in (out, ascii_out):
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(os.path.join(folder, files[-1]))
        reader.Update()
        pd = reader.GetOutput().GetPointData()
        arrays[folder] = {name: vtk_to_numpy(pd.GetArray(name)) for name in
                          ("radius", "velocity", "angular_velocity", "species", "id", "fixed")}
        arrays[folder]["position"] = vtk_to_numpy(reader.GetOutput().GetPoints().GetData())
    for name, values in arrays[out].items():
        other = arrays[ascii_out][name]
        assert values.shape == other.shape, name
        assert abs(values - other).max() <= 1e-8 * max(1.0, abs(values).max()), name
    assert list(arrays[out]["fixed"]) == [0] * 5
    # particles = "all": every particle at every written step, by id.
    with open(os.path.join(ascii_out, "trajectory.csv")) as f:
        lines = f.read().splitlines()[1:]
    assert [int(l.split(",")[1]) for l in lines[:5]] == [0, 1, 2, 3, 4], lines[:5]
    assert len(lines) % 5 == 0, len(lines)
    print("binary and text VTK agree; the fixed flag; a trajectory of all particles: ok")


if __name__ == "__main__":
    main()
