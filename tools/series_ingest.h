// IngestSeries: a time series ingested in one call, one Store::Ingest per step (storage/sources/
// time_series.h expands the command line into the steps). What `voxstore ingest --timesteps` runs.
//
// Every step is opened and checked before the first is ingested: a missing or unreadable file, or
// a grid or sample type unlike the first step's, is a one-line error naming that file, and nothing
// is ingested. Steps are then ingested in order, each published on its own (replacing a published
// step, as a single ingest does), so a failed, cancelled or killed series keeps every step it
// published; with `resume` the steps already published are skipped, so running the same command
// again goes on where it stopped.
//
// Not thread-safe; `store`, `fs` and `progress` are borrowed for the call.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "storage/sources/time_series.h"
#include "voxstore/progress.h"
#include "voxstore/store.h"

namespace voxstore::tools {

struct SeriesStepResult {
  int64_t timestep = 0;
  std::string input;  // the source's Describe()
  IngestResult result;
};

struct SeriesIngestResult {
  std::vector<SeriesStepResult> ingested;  // in time-step order
  std::vector<int64_t> skipped;            // already published (resume)
  uint64_t input_bytes = 0;                // of the ingested steps
  double seconds = 0;                      // wall time of the whole series
};

// `progress` (may be null) gets one Start with the input bytes of every step to ingest and the
// bytes of each as it is read; it may cancel (then kCancelled; the steps before stay published).
Result<SeriesIngestResult> IngestSeries(Store* store, FileSystem* fs, const std::vector<SeriesStep>& steps,
                                        const IngestOptions& options, bool resume, Progress* progress);

}  // namespace voxstore::tools
