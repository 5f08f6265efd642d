// voxstore.Mesh (python/mesh.h) and its file output.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "python/bindings.h"
#include "python/errors.h"
#include "python/mesh.h"

namespace py = pybind11;

namespace voxstore::python {
namespace {

// An N × 3 view of `values` (N = size / 3) owned by `owner`.
template <typename T>
py::array View(const std::vector<T>& values, const py::capsule& owner) {
  const auto rows = static_cast<py::ssize_t>(values.size() / 3);
  return py::array_t<T>({rows, py::ssize_t{3}}, {py::ssize_t{3 * sizeof(T)}, py::ssize_t{sizeof(T)}}, values.data(),
                        owner);
}

// Writes the arrays (validated here: they are the user's to change) through OpenMeshFile.
void Save(const PyMesh& mesh, const std::string& path) {
  auto rows3 = [](const py::array& a, const char* name, const py::dtype& dtype) {
    if (a.ndim() != 2 || a.shape(1) != 3 || !a.dtype().equal(dtype) || !(a.flags() & py::array::c_style)) {
      ThrowStatus(Status::InvalidArgument(std::string("Mesh.") + name + ": expected a C-contiguous N x 3 " +
                                          std::string(py::str(static_cast<const py::handle&>(dtype))) + " array"));
    }
    return static_cast<size_t>(a.shape(0));
  };
  const size_t vertices = rows3(mesh.vertices, "vertices", py::dtype::of<float>());
  const size_t triangles = rows3(mesh.faces, "faces", py::dtype::of<uint32_t>());
  const bool has_normals = !mesh.normals.is_none();
  py::array normals = has_normals ? py::array(mesh.normals) : py::array_t<float>(std::vector<py::ssize_t>{0, 3});
  if (has_normals && rows3(normals, "normals", py::dtype::of<float>()) != vertices) {
    ThrowStatus(Status::InvalidArgument("Mesh.normals: expected one normal per vertex"));
  }
  const auto* faces = static_cast<const uint32_t*>(mesh.faces.data());
  for (size_t i = 0; i < 3 * triangles; ++i) {
    if (faces[i] >= vertices) {
      ThrowStatus(Status::InvalidArgument("Mesh.faces: index " + std::to_string(faces[i]) + " of " +
                                          std::to_string(vertices) + " vertices"));
    }
  }
  const std::span<const float> positions(static_cast<const float*>(mesh.vertices.data()), 3 * vertices);
  const std::span<const float> normal_values(static_cast<const float*>(normals.data()), has_normals ? 3 * vertices : 0);
  const std::span<const uint32_t> indices(faces, 3 * triangles);
  Status written;
  {
    py::gil_scoped_release release;
    written = [&]() -> Status {
      VOXSTORE_ASSIGN_OR_RETURN(auto sink, OpenMeshFile(path, has_normals));
      VOXSTORE_RETURN_IF_ERROR(sink->AddVertices(positions, normal_values));
      VOXSTORE_RETURN_IF_ERROR(sink->AddTriangles(indices));
      return sink->Finish();
    }();
  }
  ThrowIfError(written);
}

}  // namespace

PyMesh WrapMesh(Mesh mesh) {
  auto* owned = new Mesh(std::move(mesh));
  py::capsule owner(owned, [](void* p) { delete static_cast<Mesh*>(p); });
  PyMesh out{View(owned->positions, owner), View(owned->triangles, owner), py::none(), py::dict()};
  if (owned->has_normals()) out.normals = View(owned->normals, owner);
  return out;
}

void BindMesh(py::module_& m) {
  py::class_<PyMesh>(m, "Mesh",
                     "An isosurface mesh in voxel space (x, y, z), indexed triangles. The arrays view the "
                     "engine's buffers without a copy and stay valid after the Store is gone.")
      .def_readonly("vertices", &PyMesh::vertices, "N x 3 float32 vertex positions (x, y, z)")
      .def_readonly("faces", &PyMesh::faces, "M x 3 uint32 vertex indices, counter-clockwise seen from the lower values")
      .def_readonly("normals", &PyMesh::normals, "N x 3 float32 unit normals, or None (query(..., normals=True))")
      .def_readonly("stats", &PyMesh::stats, "The query's figures: the keys of `voxstore query --json`")
      .def_property_readonly("vertex_count", [](const PyMesh& mesh) { return mesh.vertices.shape(0); })
      .def_property_readonly("triangle_count", [](const PyMesh& mesh) { return mesh.faces.shape(0); })
      .def(
          "save", [](const PyMesh& mesh, const py::object& path) { Save(mesh, py::str(path)); }, py::arg("path"),
          "Writes the mesh to path, the format by its extension: .stl, .obj, .glb, else binary PLY. The file "
          "appears whole or not at all.")
      .def(
          "to_ply",
          [](const PyMesh& mesh, const py::object& path) {
            const std::string name = py::str(path);
            if (name.size() < 4 || name.compare(name.size() - 4, 4, ".ply") != 0) {
              ThrowStatus(Status::InvalidArgument("Mesh.to_ply '" + name + "': expected a path ending in .ply"));
            }
            Save(mesh, name);
          },
          py::arg("path"),
          "Writes the mesh as binary little-endian PLY (with normals when it has them); use a .ply path.")
      .def("__repr__", [](const PyMesh& mesh) {
        return "<voxstore.Mesh " + std::to_string(mesh.vertices.shape(0)) + " vertices, " +
               std::to_string(mesh.faces.shape(0)) + " triangles" + (mesh.normals.is_none() ? "" : ", normals") + ">";
      });
}

}  // namespace voxstore::python
