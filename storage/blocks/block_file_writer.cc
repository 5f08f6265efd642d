#include "storage/blocks/block_file_writer.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "storage/base/checksum.h"
#include "storage/base/endian.h"
#include "storage/blocks/block_format.h"
#include "storage/blocks/block_grid.h"

namespace voxstore {
namespace {

// Gathers block (i, j) of the current layer from `slab` (slices z0..z0+zn-1 of the volume) into
// `values`, clamping coordinates beyond the volume; returns its (min, max).
template <typename T>
std::pair<T, T> GatherBlock(const BlockGrid& grid, const std::vector<T>& slab, int64_t zn, int64_t i, int64_t j,
                            std::vector<T>* values) {
  const Dims& d = grid.dims();
  const int s = grid.side();
  const int64_t ox = i * grid.b(), oy = j * grid.b();
  T lo = slab[static_cast<size_t>(ox + d.x * oy)], hi = lo;
  size_t n = 0;
  for (int lz = 0; lz < s; ++lz) {
    const int64_t z = std::min<int64_t>(lz, zn - 1);
    for (int ly = 0; ly < s; ++ly) {
      const int64_t y = std::min<int64_t>(oy + ly, d.y - 1);
      const T* row = slab.data() + (z * d.y + y) * d.x;
      for (int lx = 0; lx < s; ++lx) {
        const T v = row[std::min<int64_t>(ox + lx, d.x - 1)];
        (*values)[n++] = v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  return {lo, hi};
}

template <typename T>
Result<BlockFileSummary> WriteTyped(FileSystem* fs, const std::string& path, VolumeSource* source, int b,
                                    Progress* progress) {
  const VolumeInfo& info = source->info();
  const BlockGrid grid(info.dims, b);
  const Dims g = grid.counts();
  const std::string tmp = path + ".tmp";
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewWritableFile(tmp));

  char header_bytes[kBlockFileHeaderBytes];
  EncodeBlockFileHeader({info.type, b, info.dims, static_cast<uint64_t>(grid.total())}, header_bytes);
  VOXSTORE_RETURN_IF_ERROR(file->Append(header_bytes, sizeof(header_bytes)));

  const int64_t slice = info.dims.SliceVoxels();
  std::vector<T> slab(static_cast<size_t>(slice * (b + 1)));
  std::vector<T> values(grid.ValueCount());
  std::vector<BlockTableEntry> table(static_cast<size_t>(grid.total()));
  const size_t payload_bytes = grid.ValueCount() * sizeof(T);
  std::string layer_bytes;
  uint64_t offset = kBlockFileHeaderBytes;
  BlockFileSummary summary;
  summary.blocks = grid.total();
  progress->Start(static_cast<uint64_t>(info.dims.z));

  for (int64_t k = 0; k < g.z; ++k) {
    const int64_t z0 = k * b;
    const int64_t z1 = std::min<int64_t>(z0 + b, info.dims.z - 1);
    if (k > 0) {  // the previous (full) layer's last slice, slot b, is this layer's first
      std::memmove(slab.data(), slab.data() + slice * b, slice * sizeof(T));
    }
    const int64_t first_new = k == 0 ? 0 : 1;
    const int64_t count = z1 - z0 + 1 - first_new;
    VOXSTORE_RETURN_IF_ERROR(
        source->ReadSlices(z0 + first_new, count, slab.data() + first_new * slice).WithContext(source->Describe()));
    progress->Advance(static_cast<uint64_t>(count));
    if (progress->Cancelled()) return Status::Cancelled(path + ": block file writing cancelled");

    layer_bytes.clear();
    for (int64_t j = 0; j < g.y; ++j) {
      for (int64_t i = 0; i < g.x; ++i) {
        auto [lo, hi] = GatherBlock<T>(grid, slab, z1 - z0 + 1, i, j, &values);
        BlockTableEntry& e = table[grid.Id(i, j, k)];
        e.vmin = static_cast<double>(lo);
        e.vmax = static_cast<double>(hi);
        if (lo == hi) {
          ++summary.constant_blocks;
          continue;
        }
        ToNativeEndian(values.data(), values.size(), sizeof(T), Endian::kLittle);  // native → LE
        e.payload_offset = offset;
        e.checksum = Checksum64(values.data(), payload_bytes);
        layer_bytes.append(reinterpret_cast<const char*>(values.data()), payload_bytes);
        offset += payload_bytes;
      }
    }
    VOXSTORE_RETURN_IF_ERROR(file->Append(layer_bytes.data(), layer_bytes.size()));
  }

  std::string table_bytes(table.size() * kBlockTableEntryBytes, '\0');
  for (size_t id = 0; id < table.size(); ++id) EncodeBlockTableEntry(table[id], &table_bytes[id * kBlockTableEntryBytes]);
  VOXSTORE_RETURN_IF_ERROR(file->Append(table_bytes.data(), table_bytes.size()));
  char footer_bytes[kBlockFileFooterBytes];
  EncodeBlockFileFooter({offset, Checksum64(table_bytes.data(), table_bytes.size())}, footer_bytes);
  VOXSTORE_RETURN_IF_ERROR(file->Append(footer_bytes, sizeof(footer_bytes)));
  summary.file_bytes = file->Size();
  VOXSTORE_RETURN_IF_ERROR(file->Sync());
  VOXSTORE_RETURN_IF_ERROR(file->Close());
  VOXSTORE_RETURN_IF_ERROR(fs->RenameFile(tmp, path));
  VOXSTORE_RETURN_IF_ERROR(fs->SyncDir(ParentDir(path)));
  return summary;
}

}  // namespace

Result<BlockFileSummary> BlockFileWriter::Write(FileSystem* fs, const std::string& path, VolumeSource* source,
                                                int b, Progress* progress) {
  VOXSTORE_RETURN_IF_ERROR(BlockGrid::Validate(source->info().dims, b).WithContext(path));
  return VisitScalarType(source->info().type,
                         [&]<typename T>() { return WriteTyped<T>(fs, path, source, b, progress); });
}

}  // namespace voxstore
