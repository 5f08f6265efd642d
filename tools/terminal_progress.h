// TerminalProgress: draws a one-line progress bar (done/total, rate, time left) on a terminal and
// stays silent otherwise (STYLE.md, practice 8). Thread-safe: Advance() may come from any thread.
#pragma once

#include <atomic>
#include <chrono>
#include <iosfwd>
#include <mutex>
#include <string>

#include "voxstore/progress.h"

namespace voxstore::tools {

class TerminalProgress final : public Progress {
 public:
  // Draws on `os` only when `enabled` (stdout is a terminal). `unit` is "B" for bytes (shown as
  // MB and MB/s) or any other label (shown as counts).
  TerminalProgress(std::ostream& os, bool enabled, std::string label, std::string unit = "B");
  ~TerminalProgress() override;
  void Start(uint64_t total) override;
  void Advance(uint64_t done) override;
  // Clears the bar's line (also done by the destructor).
  void Finish();

 private:
  void Draw(bool force);
  std::ostream& os_;
  const bool enabled_;
  const std::string label_, unit_;
  std::atomic<uint64_t> total_{0}, done_{0};
  std::mutex mu_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool drawn_ = false;
};

}  // namespace voxstore::tools
