#include "query/isosurface.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>

#include "storage/base/parallel.h"

namespace voxstore::query {
namespace {

// Hands batches to the merger in index order, whichever thread finishes them; the thread that
// completes the next batch in order merges every batch that is ready. Threads that run more than
// `max_waiting` batches ahead wait, which bounds memory.
class BatchSequencer {
 public:
  BatchSequencer(MeshMerger* merger, size_t max_waiting) : merger_(merger), max_waiting_(max_waiting) {}

  Status Submit(int64_t index, BatchMesh batch) {
    std::unique_lock<std::mutex> lock(mu_);
    if (!failure_.ok()) return failure_;
    waiting_.emplace(index, std::move(batch));
    if (merging_) {
      ready_.wait(lock, [&] { return !failure_.ok() || waiting_.size() <= max_waiting_; });
      return failure_;
    }
    merging_ = true;
    for (auto it = waiting_.find(next_); failure_.ok() && it != waiting_.end(); it = waiting_.find(next_)) {
      BatchMesh ready = std::move(it->second);
      waiting_.erase(it);
      lock.unlock();
      Status s = merger_->Merge(ready);
      lock.lock();
      if (!s.ok()) failure_ = s;
      ++next_;
      ready_.notify_all();
    }
    merging_ = false;
    return failure_;
  }
  // Stops the sequence after a failure elsewhere (the missing batch will never come).
  void Abort(const Status& why) {
    std::lock_guard<std::mutex> lock(mu_);
    if (failure_.ok()) failure_ = why;
    ready_.notify_all();
  }

 private:
  MeshMerger* merger_;
  const size_t max_waiting_;
  std::mutex mu_;
  std::condition_variable ready_;
  std::map<int64_t, BatchMesh> waiting_;
  int64_t next_ = 0;
  bool merging_ = false;
  Status failure_;
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

template <typename T>
IsosurfaceExtractor<T>::IsosurfaceExtractor(const MetacellGrid& grid, double iso,
                                            const IsosurfaceOptions& options, MeshSink* sink)
    : grid_(grid), iso_(iso), options_(options), sink_(sink), merger_(sink) {}

template <typename T>
Status IsosurfaceExtractor<T>::Validate() const {
  VOXSTORE_RETURN_IF_ERROR(MetacellGrid::Validate(grid_.dims(), grid_.m()));
  if (std::isnan(iso_)) return Status::InvalidArgument("isovalue nan: expected a number");
  if (options_.records_per_batch < 1) {
    return Status::InvalidArgument("records per batch " + std::to_string(options_.records_per_batch) +
                                   ": expected at least 1");
  }
  return Status::Ok();
}

template <typename T>
Status IsosurfaceExtractor<T>::Add(std::span<const RecordSpan> spans) {
  const auto start = std::chrono::steady_clock::now();
  VOXSTORE_RETURN_IF_ERROR(Validate());
  const size_t record_bytes = grid_.RecordBytes(ScalarTypeOf<T>::value);
  // Work items: pieces of the spans of at most per_item records.
  size_t count = 0;
  for (const RecordSpan& span : spans) count += span.count;
  const size_t per_item = static_cast<size_t>(
      std::clamp<int64_t>(static_cast<int64_t>(count) / kWorkItemsPerAdd, 1, options_.records_per_batch));
  std::vector<RecordSpan> items;
  items.reserve(count / per_item + spans.size());
  for (const RecordSpan& span : spans) {
    for (size_t first = 0; first < span.count; first += per_item) {
      items.push_back({span.records + first * record_bytes, std::min(per_item, span.count - first)});
    }
  }
  const int64_t batches = static_cast<int64_t>(items.size());
  const int threads = ResolveThreads(options_.threads);
  BatchSequencer sequencer(&merger_, 2 * static_cast<size_t>(threads) + 2);
  Progress* progress = options_.progress != nullptr ? options_.progress : NoProgress();
  Status status = ParallelFor(batches, 1, threads, [&](int64_t begin, int64_t end) -> Status {
    for (int64_t b = begin; b < end; ++b) {
      const RecordSpan& item = items[static_cast<size_t>(b)];
      Status s = progress->Cancelled() ? Status::Cancelled("isosurface extraction cancelled") : Status::Ok();
      std::unique_ptr<MetacellTriangulator<T>> triangulator = TakeTriangulator();
      for (size_t r = 0; s.ok() && r < item.count; ++r)
        s = triangulator->Add(item.records + r * record_bytes);
      BatchMesh batch = triangulator->TakeBatch();
      ReturnTriangulator(std::move(triangulator));
      if (!s.ok()) {
        sequencer.Abort(s);
        return s;
      }
      VOXSTORE_RETURN_IF_ERROR(sequencer.Submit(b, std::move(batch)));
      progress->Advance(item.count);
    }
    return Status::Ok();
  });
  UpdateStats(SecondsSince(start));
  return status;
}

template <typename T>
std::unique_ptr<MetacellTriangulator<T>> IsosurfaceExtractor<T>::TakeTriangulator() {
  {
    std::lock_guard<std::mutex> lock(idle_mu_);
    if (!idle_.empty()) {
      std::unique_ptr<MetacellTriangulator<T>> triangulator = std::move(idle_.back());
      idle_.pop_back();
      return triangulator;
    }
  }
  return std::make_unique<MetacellTriangulator<T>>(grid_, iso_, options_.normals);
}

template <typename T>
void IsosurfaceExtractor<T>::ReturnTriangulator(std::unique_ptr<MetacellTriangulator<T>> triangulator) {
  std::lock_guard<std::mutex> lock(idle_mu_);
  idle_.push_back(std::move(triangulator));
}

template <typename T>
Status IsosurfaceExtractor<T>::Finish() {
  const auto start = std::chrono::steady_clock::now();
  Status status = sink_->Finish();
  const double seconds = SecondsSince(start);
  finish_seconds_ += seconds;
  UpdateStats(seconds);
  return status;
}

template <typename T>
void IsosurfaceExtractor<T>::UpdateStats(double seconds) {
  stats_.metacells = merger_.metacells();
  stats_.active_cells = merger_.active_cells();
  stats_.triangles = merger_.triangles();
  stats_.vertices = merger_.vertices();
  stats_.seconds += seconds;
  stats_.output_seconds = finish_seconds_ + merger_.sink_seconds();
}

template class IsosurfaceExtractor<uint8_t>;
template class IsosurfaceExtractor<uint16_t>;
template class IsosurfaceExtractor<int16_t>;
template class IsosurfaceExtractor<float>;

}  // namespace voxstore::query
