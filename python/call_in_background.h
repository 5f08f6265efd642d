// CallInBackground: how the module runs long library calls (ingest, queries, synth) with the GIL
// released and still answers Ctrl-C promptly. The work runs on a thread of its own; the calling
// thread, which holds the GIL, waits for it in short slices, and between slices runs Python's
// signal handlers (PyErr_CheckSignals) and `on_tick` (e.g. a progress callback). When either
// raises, the cancel flag is set, the work is awaited (the library stops at its next check of
// Progress::Cancelled() or of the flag) and the Python exception (KeyboardInterrupt for Ctrl-C)
// propagates. Signals reach only the main thread, so a call from another thread is not interrupted.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>

#include "voxstore/progress.h"
#include "voxstore/query.h"
#include "voxstore/status.h"

namespace voxstore::python {

// Runs `work` (which must not touch Python objects) as above; returns its Status. Throws
// pybind11::error_already_set when Python raised; rethrows what `work` threw.
Status CallInBackground(const std::function<Status()>& work, std::atomic<bool>& cancel,
                        const std::function<void()>& on_tick = {});

// A Progress that counts atomically for on_tick to read and reports Cancelled() from the flag.
class FlagProgress final : public Progress {
 public:
  explicit FlagProgress(const std::atomic<bool>& cancel) : cancel_(cancel) {}
  void Start(uint64_t total) override { total_ = total; }
  void Advance(uint64_t done) override { done_ += done; }
  bool Cancelled() const override { return cancel_; }
  uint64_t total() const { return total_; }
  uint64_t done() const { return done_; }

 private:
  const std::atomic<bool>& cancel_;
  std::atomic<uint64_t> total_{0}, done_{0};
};

// Forwards to `sink`, failing with kCancelled once the flag is set: queries take no Progress, and
// stop at the sink's next piece.
class CancellableSink final : public MeshSink {
 public:
  CancellableSink(MeshSink* sink, const std::atomic<bool>& cancel) : sink_(sink), cancel_(cancel) {}
  Status AddVertices(std::span<const float> positions, std::span<const float> normals) override;
  Status AddTriangles(std::span<const uint32_t> indices) override;
  Status Finish() override { return sink_->Finish(); }

 private:
  MeshSink* sink_;
  const std::atomic<bool>& cancel_;
};

}  // namespace voxstore::python
