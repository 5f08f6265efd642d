#!/usr/bin/env python3
"""Counts vtkFlyingEdges3D's isosurface triangles and vertices, to check voxstore's against.

Run it with a Python that can import vtk (Debian's python3-vtk9 provides it for /usr/bin/python3).

  vtk_flying_edges_check.py --raw FILE --dims X,Y,Z --type uint8|uint16|int16|float32 --iso L [--iso L ...]
      FILE holds X*Y*Z little-endian samples, x fastest. Prints one JSON object per isovalue:
      {"iso": L, "triangles": n, "vertices": n}
  vtk_flying_edges_check.py --cases
      Triangulates the 256 marching-cubes cases, one 2x2x2 volume each (corner i at VTK's corner
      i, value 1 inside, 0 outside, isovalue 0.5). Prints {"cases": [...]}: per case the list of
      triangles, each three points in doubled voxel coordinates (edge midpoints are integral).

vtkFlyingEdges3D runs with its defaults (one point per intersected edge, points shared between
triangles) and with normals, gradients and scalars off.
"""
import argparse
import json
import sys

import vtk

SCALAR_TYPES = {
    "uint8": vtk.VTK_UNSIGNED_CHAR,
    "uint16": vtk.VTK_UNSIGNED_SHORT,
    "int16": vtk.VTK_SHORT,
    "float32": vtk.VTK_FLOAT,
}
CORNERS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]


def flying_edges(image_port_or_data, iso, from_port):
    fe = vtk.vtkFlyingEdges3D()
    if from_port:
        fe.SetInputConnection(image_port_or_data)
    else:
        fe.SetInputData(image_port_or_data)
    fe.SetValue(0, iso)
    fe.ComputeNormalsOff()
    fe.ComputeGradientsOff()
    fe.ComputeScalarsOff()
    fe.Update()
    return fe.GetOutput()


def read_raw(path, dims, scalar_type):
    reader = vtk.vtkImageReader()
    reader.SetFileName(path)
    reader.SetDataScalarType(SCALAR_TYPES[scalar_type])
    reader.SetDataByteOrderToLittleEndian()
    reader.SetFileDimensionality(3)
    reader.SetFileLowerLeft(True)  # rows in file order: y grows with the row, as voxstore reads it
    reader.SetNumberOfScalarComponents(1)
    reader.SetHeaderSize(0)
    reader.SetDataExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1)
    reader.Update()
    return reader


def triangles_of(poly):
    cells = poly.GetPolys()
    cells.InitTraversal()
    ids = vtk.vtkIdList()
    triangles = []
    while cells.GetNextCell(ids):
        points = [poly.GetPoint(ids.GetId(k)) for k in range(ids.GetNumberOfIds())]
        triangles.append([[round(2 * c) for c in p] for p in points])
    return triangles


def cases():
    result = []
    for case in range(256):
        image = vtk.vtkImageData()
        image.SetDimensions(2, 2, 2)
        values = vtk.vtkFloatArray()
        values.SetNumberOfTuples(8)
        for corner, (x, y, z) in enumerate(CORNERS):
            values.SetValue(x + 2 * y + 4 * z, 1.0 if (case >> corner) & 1 else 0.0)
        image.GetPointData().SetScalars(values)
        result.append(triangles_of(flying_edges(image, 0.5, from_port=False)))
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--raw")
    parser.add_argument("--dims")
    parser.add_argument("--type", choices=sorted(SCALAR_TYPES))
    parser.add_argument("--iso", type=float, action="append", default=[])
    parser.add_argument("--cases", action="store_true")
    args = parser.parse_args()
    if args.cases:
        print(json.dumps({"cases": cases()}))
        return 0
    if not (args.raw and args.dims and args.type and args.iso):
        parser.error("--raw, --dims, --type and at least one --iso are required (or --cases)")
    dims = [int(d) for d in args.dims.replace("x", ",").split(",")]
    if len(dims) != 3 or min(dims) < 2:
        parser.error("--dims %s: expected X,Y,Z, each at least 2" % args.dims)
    reader = read_raw(args.raw, dims, args.type)
    for iso in args.iso:
        poly = flying_edges(reader.GetOutputPort(), iso, from_port=True)
        print(json.dumps({"iso": iso, "triangles": poly.GetNumberOfPolys(), "vertices": poly.GetNumberOfPoints()}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
