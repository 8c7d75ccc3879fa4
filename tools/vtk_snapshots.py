"""A run's VTK particle snapshots (particles.pvd and vtk/*.vtp), read with Debian's
python3-vtk: the tools' one reader."""

import os
import xml.etree.ElementTree as ET

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def snapshots(folder):
    """(time, path) of every snapshot in the run folder, in the order written."""
    tree = ET.parse(os.path.join(folder, "particles.pvd"))
    for ds in tree.getroot().iter("DataSet"):
        yield float(ds.get("timestep")), os.path.join(folder, ds.get("file"))


def read(path, *arrays):
    """The positions (N x 3) and the named point-data arrays of one snapshot."""
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    out = r.GetOutput()
    x = vtk_to_numpy(out.GetPoints().GetData())
    data = out.GetPointData()
    return (x, *[vtk_to_numpy(data.GetArray(a)) for a in arrays])
