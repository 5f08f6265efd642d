// The parts of the voxstore Python module, each registered on the module by module.cc.
#pragma once

#include <pybind11/pybind11.h>

namespace voxstore::python {

void BindErrors(pybind11::module_& m);  // errors.cc
void BindMesh(pybind11::module_& m);    // mesh_bindings.cc
void BindRender(pybind11::module_& m);  // render_bindings.cc (after BindStore: it adds Store.render)
void BindStore(pybind11::module_& m);   // store_bindings.cc
void BindSynth(pybind11::module_& m);   // synth_bindings.cc

}  // namespace voxstore::python
