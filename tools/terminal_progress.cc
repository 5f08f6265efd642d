#include "tools/terminal_progress.h"

#include <cstdio>
#include <ostream>

namespace voxstore::tools {

TerminalProgress::TerminalProgress(std::ostream& os, bool enabled, std::string label, std::string unit)
    : os_(os), enabled_(enabled), label_(std::move(label)), unit_(std::move(unit)),
      start_(std::chrono::steady_clock::now()) {}

TerminalProgress::~TerminalProgress() { Finish(); }

void TerminalProgress::Start(uint64_t total) {
  total_ = total;
  done_ = 0;
  start_ = std::chrono::steady_clock::now();
}

void TerminalProgress::Advance(uint64_t done) {
  done_ += done;
  if (enabled_) Draw(false);
}

void TerminalProgress::Finish() {
  if (!enabled_ || !drawn_) return;
  std::lock_guard<std::mutex> lock(mu_);
  os_ << "\r\033[K" << std::flush;
  drawn_ = false;
}

void TerminalProgress::Draw(bool force) {
  std::unique_lock<std::mutex> lock(mu_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another thread is drawing; skip this update
  const auto now = std::chrono::steady_clock::now();
  if (!force && drawn_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double done = static_cast<double>(done_.load()), total = static_cast<double>(total_.load());
  const double frac = total > 0 ? std::min(1.0, done / total) : 0.0;
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double left = rate > 0 ? (total - done) / rate : 0.0;
  const int width = 30, filled = static_cast<int>(frac * width);
  char line[256];
  if (unit_ == "B") {
    std::snprintf(line, sizeof line, "%s [%-*s] %5.1f%% %.0f/%.0f MB %.0f MB/s %.0fs left", label_.c_str(), width,
                  std::string(filled, '#').c_str(), frac * 100, done / 1e6, total / 1e6, rate / 1e6, left);
  } else {
    std::snprintf(line, sizeof line, "%s [%-*s] %5.1f%% %.0f/%.0f %s %.0fs left", label_.c_str(), width,
                  std::string(filled, '#').c_str(), frac * 100, done, total, unit_.c_str(), left);
  }
  os_ << "\r\033[K" << line << std::flush;
}

}  // namespace voxstore::tools
