// PYBIND11_MODULE(voxstore): the module's entry point; the classes and functions live in the
// *_bindings.cc files.
#include "python/bindings.h"

PYBIND11_MODULE(voxstore, m) {
  m.doc() =
      "voxstore: out-of-core volume stores with isosurface queries, as numpy arrays.\n\n"
      "  store = voxstore.Store.create('scan.vox')\n"
      "  store.ingest(volume, timestep=0)        # a (z, y, x) numpy array or a file path\n"
      "  mesh = store.query(0, 128.0)            # mesh.vertices, mesh.faces: numpy views\n"
      "  mesh.to_ply('surface.ply')\n"
      "  frame = store.render(0, iso=128.0, view='far', size=(512, 512))  # frame.rgba, frame.depth\n";
  voxstore::python::BindErrors(m);
  voxstore::python::BindMesh(m);
  voxstore::python::BindStore(m);
  voxstore::python::BindRender(m);
  voxstore::python::BindSynth(m);
}
