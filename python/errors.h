// voxstore.Error and its subclasses: a failed Status becomes a Python exception whose message is
// the Status' one line (the same line the CLI prints). The class says what a caller may branch on:
// NotFoundError (missing store or time step), CorruptionError (damaged file),
// InvalidArgumentError (bad argument; also a ValueError), CancelledError (the work was cancelled);
// anything else is a plain voxstore.Error.
#pragma once

#include <pybind11/pybind11.h>

#include <utility>

#include "voxstore/status.h"

namespace voxstore::python {

// Raises the Python exception of `status` (REQUIRES: !status.ok()).
[[noreturn]] void ThrowStatus(const Status& status);

inline void ThrowIfError(const Status& status) {
  if (!status.ok()) ThrowStatus(status);
}

template <typename T>
T ValueOrThrow(Result<T> result) {
  if (!result.ok()) ThrowStatus(result.status());
  return std::move(result).value();
}

}  // namespace voxstore::python
