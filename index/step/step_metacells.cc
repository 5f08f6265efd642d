#include "index/step/step_metacells.h"

#include <algorithm>
#include <vector>

#include "index/step/gradient_ranges.h"
#include "index/step/partitioned_reader.h"
#include "index/step/time_step_ingest.h"
#include "storage/blocks/block_format.h"
#include "storage/metacell/metacell_record.h"
#include "storage/store/blob_file.h"

namespace voxstore::index {

std::optional<std::pair<size_t, uint64_t>> StepMetacells::Locate(uint32_t id) const {
  for (size_t p = 0; p < parts.size(); ++p) {
    if (auto r = parts[p].map->RecordOf(id)) return std::make_pair(p, *r);
  }
  return std::nullopt;
}

ValueRange StepMetacells::SubBlockRange(uint32_t id, int index) const {
  for (const StepMetacellPart& part : parts) {
    if (part.map->RecordOf(id)) return part.map->SubBlockRange(id, index);
  }
  return range(id);
}

Status StepMetacells::ReadMetacells(std::span<const uint32_t> ids, const MetacellSink& sink) const {
  std::vector<std::vector<std::pair<uint64_t, uint32_t>>> wanted(parts.size());  // (record, id)
  for (uint32_t id : ids) {
    if (auto at = Locate(id)) {
      wanted[at->first].emplace_back(at->second, id);
      continue;
    }
    const ValueRange r = range(id);
    if (r.vmin != r.vmax) {
      return Status::Corruption("time step " + std::to_string(timestep) + " of store " + store + ": metacell " +
                                std::to_string(id) + " is in no partition's bricks");
    }
    VOXSTORE_RETURN_IF_ERROR(sink(id, nullptr));
  }
  for (size_t p = 0; p < parts.size(); ++p) {
    auto& records = wanted[p];
    std::sort(records.begin(), records.end());
    records.erase(std::unique(records.begin(), records.end()), records.end());
    const BrickFileReader& bricks = *parts[p].bricks;
    const size_t rb = bricks.record_bytes();
    const uint64_t per = bricks.records_per_chunk();
    auto serve = [&](const std::pair<uint64_t, uint32_t>& want, const char* chunk_records) -> Status {
      const char* record = chunk_records + (want.first % per) * rb;
      if (RecordId(record) != want.second) {
        return Status::Corruption(bricks.path() + ": record " + std::to_string(want.first) + " holds metacell " +
                                  std::to_string(RecordId(record)) + ", its metacell map says " +
                                  std::to_string(want.second));
      }
      return sink(want.second, record);
    };
    // Records of cached chunks first; the others' chunks are read whole, adjacent ones together.
    std::vector<std::pair<uint64_t, uint32_t>> pending;
    for (const auto& want : records) {
      if (auto chunk = chunks->Find(p, want.first / per)) {
        VOXSTORE_RETURN_IF_ERROR(serve(want, chunk->data()));
      } else {
        pending.push_back(want);
      }
    }
    if (pending.empty()) continue;
    std::vector<RecordRange> ranges;
    for (const auto& [record, id] : pending) {
      const uint64_t first = record / per * per;
      if (!ranges.empty() && ranges.back().first + ranges.back().count > first) continue;  // chunk already listed
      const uint64_t count = std::min(per, bricks.record_count() - first);
      if (!ranges.empty() && ranges.back().first + ranges.back().count == first) {
        ranges.back().count += count;
      } else {
        ranges.push_back({first, count});
      }
    }
    // The records stream in range order; each chunk, once complete, serves its records and is kept.
    size_t range_at = 0, pending_at = 0;
    uint64_t next = ranges[0].first;
    auto chunk = std::make_shared<std::vector<char>>();
    VOXSTORE_RETURN_IF_ERROR(bricks.ReadRanges(ranges, {}, [&](const char* recs, size_t n) -> Status {
      for (size_t i = 0; i < n; ++i) {
        const uint64_t r = next++;
        if (next == ranges[range_at].first + ranges[range_at].count && range_at + 1 < ranges.size()) {
          next = ranges[++range_at].first;
        }
        chunk->insert(chunk->end(), recs + i * rb, recs + (i + 1) * rb);
        const uint64_t c = r / per;
        if (r + 1 != std::min((c + 1) * per, bricks.record_count())) continue;
        for (; pending_at < pending.size() && pending[pending_at].first / per == c; ++pending_at) {
          VOXSTORE_RETURN_IF_ERROR(serve(pending[pending_at], chunk->data()));
        }
        chunks->Insert(p, c, std::move(chunk));
        chunk = std::make_shared<std::vector<char>>();
      }
      return Status::Ok();
    }).status());
  }
  return Status::Ok();
}

Status StepMetacells::ReadMetacell(uint32_t id, const MetacellSink& sink) const {
  return ReadMetacells({&id, 1}, sink);
}

uint64_t StepMetacells::bytes_read() const {
  uint64_t bytes = 0;
  for (const StepMetacellPart& part : parts) bytes += part.bricks->stats().bytes_read;
  return bytes;
}

Result<std::unique_ptr<StepMetacells>> OpenStepMetacells(FileSystem* fs, const std::string& store, int64_t timestep,
                                                         const FileOptions& brick_file_options) {
  VOXSTORE_ASSIGN_OR_RETURN(PartitionedStore partitioned, OpenPartitionedStore(fs, store));
  return OpenStepMetacells(fs, partitioned, timestep, brick_file_options);
}

Result<std::unique_ptr<StepMetacells>> OpenStepMetacells(FileSystem* fs, const PartitionedStore& partitioned,
                                                         int64_t timestep, const FileOptions& brick_file_options) {
  const std::string& store = partitioned.catalog.dir();
  auto step = std::make_unique<StepMetacells>();
  step->chunks = std::make_unique<RecordChunkCache>(kStepChunkCacheBytes);
  step->store = store;
  step->timestep = timestep;
  step->info = partitioned.catalog.description().volume;
  step->grid = MetacellGrid(step->info.dims, partitioned.catalog.description().metacell_size);
  for (int r = 0; r < partitioned.partitions(); ++r) {
    VOXSTORE_ASSIGN_OR_RETURN(Catalog catalog, OpenPartitionCatalog(fs, partitioned, r));
    VOXSTORE_RETURN_IF_ERROR(CheckPartitionStep(partitioned, r, catalog, timestep));
    const std::string dir = catalog.StepPath(*catalog.Find(timestep));
    const std::string map_path = JoinPath(dir, kMetacellMapFileName);
    if (!fs->FileExists(map_path)) {
      // An earlier version's step: every partition held the block files of the whole volume.
      if (fs->FileExists(JoinPath(dir, BlockFileName(8)))) {
        step->parts.clear();
        step->block_dir = dir;
        return step;
      }
      return Status::NotFound("time step " + std::to_string(timestep) + " of store " + store +
                              ": written by an earlier voxstore without block files (no " + map_path +
                              "); ingest it again to render it");
    }
    StepMetacellPart part;
    VOXSTORE_ASSIGN_OR_RETURN(part.bricks,
                              BrickFileReader::Open(fs, JoinPath(dir, kBricksFileName), brick_file_options));
    VOXSTORE_ASSIGN_OR_RETURN(part.map, MetacellMap::Open(fs, map_path, step->grid, step->info.type));
    if (part.bricks->record_bytes() != step->grid.RecordBytes(step->info.type) ||
        part.bricks->record_count() != part.map->held()) {
      return Status::Corruption(part.bricks->path() + ": holds " + std::to_string(part.bricks->record_count()) +
                                " records of " + std::to_string(part.bricks->record_bytes()) + " bytes, " + map_path +
                                " locates " + std::to_string(part.map->held()));
    }
    step->parts.push_back(std::move(part));
    const std::string gradient_path = JoinPath(dir, kGradientRangesFileName);
    if (r == 0 && fs->FileExists(gradient_path)) {
      VOXSTORE_ASSIGN_OR_RETURN(std::string payload, ReadBlobFile(fs, gradient_path, kGradientRangesBlobKind));
      VOXSTORE_ASSIGN_OR_RETURN(step->gradient_ranges, DecodeGradientRanges(payload, static_cast<uint64_t>(
                                                                                         step->grid.total()),
                                                                            gradient_path));
    }
  }
  return step;
}

}  // namespace voxstore::index
