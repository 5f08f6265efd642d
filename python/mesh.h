// voxstore.Mesh: a query's mesh as numpy arrays that view the engine's buffers (no copy). The
// arrays' base is a capsule owning the voxstore::Mesh, so they stay valid after the Mesh, the
// Store and everything else are gone.
#pragma once

#include <pybind11/numpy.h>

#include "voxstore/query.h"

namespace voxstore::python {

struct PyMesh {
  pybind11::array vertices;  // N × 3 float32, voxel space (x, y, z)
  pybind11::array faces;     // M × 3 uint32 vertex indices
  pybind11::object normals;  // N × 3 float32, or None
  pybind11::dict stats;      // the query's figures (the keys of `voxstore query --json`)
};

// Wraps `mesh` without copying its buffers.
PyMesh WrapMesh(Mesh mesh);

}  // namespace voxstore::python
