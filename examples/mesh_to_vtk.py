"""An isosurface from a voxstore store into a VTK vtkPolyData, without copying the mesh twice.

Usage: python3 mesh_to_vtk.py OUT.vtp [STORE_DIR]
Makes a Marschner-Lobb volume with voxstore.synth, ingests it into STORE_DIR (default: a temporary
directory), queries the isosurface 0.5 with normals and writes it as VTK XML PolyData. Needs the
voxstore module (PYTHONPATH=build/python, or installed) and VTK (Debian: python3-vtk9).
"""
import sys
import tempfile

import numpy as np
import voxstore
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter


def to_polydata(mesh):
    """mesh.vertices and mesh.normals become VTK arrays sharing their memory (numpy_support keeps a
    reference); the faces become a cell array of offsets and connectivity."""
    points = vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(mesh.vertices))
    offsets = np.arange(0, 3 * mesh.triangle_count + 1, 3, dtype=np.int64)
    cells = vtkCellArray()
    cells.SetData(numpy_support.numpy_to_vtkIdTypeArray(offsets, deep=True),
                  numpy_support.numpy_to_vtkIdTypeArray(mesh.faces.astype(np.int64).ravel(), deep=True))
    polydata = vtkPolyData()
    polydata.SetPoints(points)
    polydata.SetPolys(cells)
    if mesh.normals is not None:
        normals = numpy_support.numpy_to_vtk(mesh.normals)
        normals.SetName("Normals")
        polydata.GetPointData().SetNormals(normals)
    return polydata


def main(out, store_dir):
    store = voxstore.Store.create(store_dir)
    store.ingest(voxstore.synth("marschner-lobb", (64, 64, 64), "float32"), timestep=0)
    mesh = store.query(0, 0.5, normals=True)
    polydata = to_polydata(mesh)
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(out)
    writer.SetInputData(polydata)
    if not writer.Write():
        sys.exit(f"mesh_to_vtk: cannot write {out}")
    print(f"{out}: {polydata.GetNumberOfPoints()} points, {polydata.GetNumberOfCells()} triangles")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: mesh_to_vtk.py OUT.vtp [STORE_DIR]")
    if len(sys.argv) == 3:
        main(sys.argv[1], sys.argv[2])
    else:
        with tempfile.TemporaryDirectory() as tmp:
            main(sys.argv[1], tmp + "/ml.vox")
