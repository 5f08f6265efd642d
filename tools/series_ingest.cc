#include "tools/series_ingest.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>

#include "storage/sources/data_stream.h"
#include "storage/sources/stream_volume_source.h"

namespace voxstore::tools {
namespace {

// One step's share of the series' bar: forwards at most `cap` units (an ingest that reads its
// input twice, for an external sort, restarts its own count) and the rest when the step is done.
class StepProgress final : public Progress {
 public:
  StepProgress(Progress* series, uint64_t cap) : series_(series), cap_(cap) {}
  void Start(uint64_t) override {}
  void Advance(uint64_t done) override {
    const uint64_t before = done_.fetch_add(done);
    const uint64_t forward = std::min(before + done, cap_) - std::min(before, cap_);
    if (forward > 0) series_->Advance(forward);
  }
  bool Cancelled() const override { return series_->Cancelled(); }
  void Finish() {
    const uint64_t before = done_.exchange(cap_);
    if (before < cap_) series_->Advance(cap_ - before);
  }

 private:
  Progress* series_;
  const uint64_t cap_;
  std::atomic<uint64_t> done_{0};
};

// The step's source, checked against the first step's grid and type.
Result<std::unique_ptr<VolumeSource>> OpenStep(FileSystem* fs, const SeriesStep& step,
                                               const VolumeInfo* first, const std::string& first_path) {
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<VolumeSource> source, OpenVolumeSource(fs, step.spec));
  const VolumeInfo& info = source->info();
  if (first != nullptr && (info.dims != first->dims || info.type != first->type)) {
    return Status::InvalidArgument(step.spec.path + ": " + ShapeString(info) + ", expected " +
                                   ShapeString(*first) + " as " + first_path +
                                   " (every step of a series has the same grid and type)");
  }
  return source;
}

}  // namespace

Result<SeriesIngestResult> IngestSeries(Store* store, FileSystem* fs, const std::vector<SeriesStep>& steps,
                                        const IngestOptions& options, bool resume, Progress* progress) {
  if (progress == nullptr) progress = NoProgress();
  const KeepDecoderScope keep_decoder;  // step t + 1 of a compressed 4-D file goes on where step t ended
  const auto start = std::chrono::steady_clock::now();
  SeriesIngestResult out;
  std::vector<int64_t> published;
  if (resume) {
    VOXSTORE_ASSIGN_OR_RETURN(published, store->Timesteps());
  }

  std::vector<const SeriesStep*> pending;
  std::optional<VolumeInfo> first;
  std::string first_path;
  for (const SeriesStep& step : steps) {
    if (std::binary_search(published.begin(), published.end(), step.timestep)) {
      out.skipped.push_back(step.timestep);
      continue;
    }
    VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<VolumeSource> source,
                              OpenStep(fs, step, first ? &*first : nullptr, first_path));
    if (!first) {
      first = source->info();
      first_path = step.spec.path;
    }
    pending.push_back(&step);
  }
  if (pending.empty()) return out;

  const uint64_t step_bytes = static_cast<uint64_t>(first->TotalBytes());
  progress->Start(step_bytes * pending.size());
  for (const SeriesStep* step : pending) {
    VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<VolumeSource> source, OpenStep(fs, *step, &*first, first_path));
    StepProgress step_progress(progress, step_bytes);
    VOXSTORE_ASSIGN_OR_RETURN(IngestResult result,
                              store->Ingest(step->timestep, source.get(), options, &step_progress));
    step_progress.Finish();
    out.input_bytes += result.input_bytes;
    out.ingested.push_back({step->timestep, source->Describe(), std::move(result)});
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace voxstore::tools
