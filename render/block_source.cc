#include "render/block_source.h"

#include <vector>

#include "index/spatial/spatial_index_file.h"
#include "storage/blocks/block_file_writer.h"

namespace voxstore::render {
namespace {

class BlockFileSource final : public BlockSource {
 public:
  explicit BlockFileSource(std::unique_ptr<BlockFileReader> reader) : reader_(std::move(reader)) {}
  const BlockGrid& grid() const override { return reader_->grid(); }
  ScalarType type() const override { return reader_->type(); }
  index::ValueRange range(uint32_t id) const override {
    const BlockTableEntry& e = reader_->entry(id);
    return {static_cast<float>(e.vmin), static_cast<float>(e.vmax)};
  }
  Status ReadBlock(uint32_t id, float* out) const override { return reader_->ReadBlockAsFloat(id, out); }
  size_t StoredBlockBytes() const override { return reader_->PayloadBytes(); }

 private:
  std::unique_ptr<BlockFileReader> reader_;
};

}  // namespace

Status BlockSource::ReadBlocks(std::span<const uint32_t> ids, const BlockSink& sink) const {
  std::vector<float> values(grid().ValueCount());
  for (uint32_t id : ids) {
    VOXSTORE_RETURN_IF_ERROR(ReadBlock(id, values.data()));
    VOXSTORE_RETURN_IF_ERROR(sink(id, values.data()));
  }
  return Status::Ok();
}

std::unique_ptr<BlockSource> NewBlockFileSource(std::unique_ptr<BlockFileReader> reader) {
  return std::make_unique<BlockFileSource>(std::move(reader));
}

Result<std::unique_ptr<BlockSource>> OpenBlockDirectory(FileSystem* fs, const std::string& dir, int b) {
  VOXSTORE_ASSIGN_OR_RETURN(auto reader, BlockFileReader::Open(fs, JoinPath(dir, BlockFileName(b))));
  return NewBlockFileSource(std::move(reader));
}

Status BuildBlockDirectory(FileSystem* fs, const std::string& dir, VolumeSource* source, std::span<const int> sizes,
                           Progress* progress) {
  VOXSTORE_RETURN_IF_ERROR(fs->CreateDirs(dir));
  for (int b : sizes) {
    const std::string path = JoinPath(dir, BlockFileName(b));
    VOXSTORE_ASSIGN_OR_RETURN(auto summary, BlockFileWriter::Write(fs, path, source, b, progress));
    (void)summary;
    VOXSTORE_ASSIGN_OR_RETURN(auto reader, BlockFileReader::Open(fs, path));
    VOXSTORE_ASSIGN_OR_RETURN(auto spatial,
                              index::WriteSpatialIndexFile(fs, JoinPath(dir, index::SpatialIndexFileName(b)), *reader));
    (void)spatial;
  }
  return Status::Ok();
}

}  // namespace voxstore::render
