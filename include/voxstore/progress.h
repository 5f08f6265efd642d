// Progress: how long-running library work (ingest, synth, queries) reports progress and learns of
// cancellation. Libraries never print (STYLE.md, practice 6); tools/ draws a bar on a terminal.
// Thread safety: implementations must accept Advance() from several threads at once.
#pragma once

#include <cstdint>

namespace voxstore {

class Progress {
 public:
  virtual ~Progress() = default;
  // Announces that the work ahead totals `total` units (bytes, slices, ...); may be called again.
  virtual void Start(uint64_t total) = 0;
  // Adds `done` units of finished work.
  virtual void Advance(uint64_t done) = 0;
  // True when the user asked to stop; work then returns Status::Cancelled.
  virtual bool Cancelled() const { return false; }
};

// A Progress that ignores everything; use where no one is watching.
class NullProgress final : public Progress {
 public:
  void Start(uint64_t) override {}
  void Advance(uint64_t) override {}
};

// The shared no-op instance.
Progress* NoProgress();

}  // namespace voxstore
