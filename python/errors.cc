#include "python/errors.h"

#include <Python.h>

#include "python/bindings.h"

namespace py = pybind11;

namespace voxstore::python {
namespace {

// The exception classes, created once when the module is imported and kept for the process's
// life (the module holds references to them too).
PyObject* g_error = nullptr;
PyObject* g_not_found = nullptr;
PyObject* g_corruption = nullptr;
PyObject* g_invalid_argument = nullptr;
PyObject* g_cancelled = nullptr;

PyObject* NewError(py::module_& m, const char* name, PyObject* bases, const char* doc) {
  const std::string qualified = std::string("voxstore.") + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!cls) throw py::error_already_set();
  m.add_object(name, py::handle(cls));  // takes a reference of its own; the new one is the global's
  return cls;
}

}  // namespace

void ThrowStatus(const Status& status) {
  PyObject* cls = g_error;
  switch (status.code()) {
    case Status::Code::kNotFound: cls = g_not_found; break;
    case Status::Code::kCorruption: cls = g_corruption; break;
    case Status::Code::kInvalidArgument: cls = g_invalid_argument; break;
    case Status::Code::kCancelled: cls = g_cancelled; break;
    default: break;
  }
  PyErr_SetString(cls, status.message().c_str());
  throw py::error_already_set();
}

void BindErrors(py::module_& m) {
  g_error = NewError(m, "Error", PyExc_Exception, "A voxstore operation failed; str(e) is its one-line message.");
  g_not_found = NewError(m, "NotFoundError", g_error, "No such store or time step.");
  g_corruption = NewError(m, "CorruptionError", g_error, "A store's file is damaged (checksum, format).");
  py::tuple invalid_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
  g_invalid_argument =
      NewError(m, "InvalidArgumentError", invalid_bases.ptr(), "An argument was refused (also a ValueError).");
  g_cancelled = NewError(m, "CancelledError", g_error, "The work was cancelled.");
}

}  // namespace voxstore::python
