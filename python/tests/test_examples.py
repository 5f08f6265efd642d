"""examples/mesh_to_vtk.py: the mesh arrives in VTK whole (read back with VTK's own reader)."""
import os
import subprocess
import sys

import numpy as np
import pytest

import voxstore

vtk = pytest.importorskip("vtkmodules.vtkIOXML")
from vtkmodules.util import numpy_support  # noqa: E402

EXAMPLE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "mesh_to_vtk.py")


def test_mesh_to_vtk_writes_the_queried_mesh_as_polydata(tmp):
    out = os.path.join(tmp, "ml.vtp")
    store_dir = os.path.join(tmp, "ml.vox")
    done = subprocess.run([sys.executable, EXAMPLE, out, store_dir], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    mesh = voxstore.Store.open(store_dir).query(0, 0.5, normals=True)
    assert done.stdout.strip() == f"{out}: {mesh.vertex_count} points, {mesh.triangle_count} triangles"
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(out)
    reader.Update()
    polydata = reader.GetOutput()
    np.testing.assert_array_equal(numpy_support.vtk_to_numpy(polydata.GetPoints().GetData()), mesh.vertices)
    connectivity = numpy_support.vtk_to_numpy(polydata.GetPolys().GetConnectivityArray())
    np.testing.assert_array_equal(connectivity.reshape(-1, 3), mesh.faces)
    np.testing.assert_array_equal(numpy_support.vtk_to_numpy(polydata.GetPointData().GetNormals()), mesh.normals)
