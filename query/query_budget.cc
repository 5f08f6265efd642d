#include "query/query_budget.h"

#include <algorithm>
#include <cstdint>
#include <string>

namespace voxstore::query {
namespace {

// Least budget beyond the brick reader's buffers: batches and the mesh merger's working set.
constexpr uint64_t kMinWorkingBytes = uint64_t{32} << 20;

}  // namespace

Result<size_t> BatchBytesWithinBudget(const QueryOptions& options, const BrickReaderOptions& reader) {
  const uint64_t reader_bytes = uint64_t(reader.requests_in_flight) * reader.max_request_bytes + reader.pooled_bytes;
  if (options.memory_budget < reader_bytes + kMinWorkingBytes) {
    return Status::InvalidArgument("memory budget " + std::to_string(options.memory_budget >> 20) +
                                   " MiB: the brick reader's buffers alone take " + std::to_string(reader_bytes >> 20) +
                                   " MiB; give at least " + std::to_string((reader_bytes + kMinWorkingBytes) >> 20) +
                                   " MiB");
  }
  const uint64_t pinned_batches = 2 * uint64_t(std::max(1, options.queue_batches) + 2);
  return std::min<size_t>(options.batch_bytes, (options.memory_budget - reader_bytes) / 2 / pinned_batches);
}

}  // namespace voxstore::query
