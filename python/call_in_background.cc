#include "python/call_in_background.h"

#include <pybind11/pybind11.h>

#include <chrono>
#include <future>
#include <thread>

namespace py = pybind11;

namespace voxstore::python {
namespace {

// How often the waiting thread takes the GIL back to look at signals and progress.
constexpr auto kTick = std::chrono::milliseconds(50);

}  // namespace

Status CallInBackground(const std::function<Status()>& work, std::atomic<bool>& cancel,
                        const std::function<void()>& on_tick) {
  std::packaged_task<Status()> task(work);
  std::future<Status> done = task.get_future();
  std::thread worker(std::move(task));
  auto finish = [&] {
    py::gil_scoped_release release;
    worker.join();
  };
  try {
    for (;;) {
      {
        py::gil_scoped_release release;
        if (done.wait_for(kTick) == std::future_status::ready) break;
      }
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (on_tick) on_tick();
    }
  } catch (...) {
    cancel = true;
    finish();
    throw;
  }
  finish();
  return done.get();
}

Status CancellableSink::AddVertices(std::span<const float> positions, std::span<const float> normals) {
  if (cancel_) return Status::Cancelled("query cancelled");
  return sink_->AddVertices(positions, normals);
}

Status CancellableSink::AddTriangles(std::span<const uint32_t> indices) {
  if (cancel_) return Status::Cancelled("query cancelled");
  return sink_->AddTriangles(indices);
}

}  // namespace voxstore::python
