// Makes a small volume in memory, ingests it into a new store, extracts an isosurface and reads a
// few voxels back. Usage: ingest_and_query [STORE_DIR] (default: a fresh directory under /tmp,
// removed at the end). Prints the query's counts; exits non-zero on any failure.
#include <voxstore/query.h>
#include <voxstore/store.h>
#include <voxstore/volume_source.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace {

// A sphere's distance field as uint8: 255 at the centre, falling by 8 per voxel.
uint8_t SphereValue(int64_t x, int64_t y, int64_t z) {
  const double d = std::sqrt(double((x - 16) * (x - 16) + (y - 16) * (y - 16) + (z - 16) * (z - 16)));
  return static_cast<uint8_t>(std::max(0.0, 255.0 - 8.0 * d));
}

// The smallest VolumeSource: computes each slice when the ingest asks for it.
class SphereSource final : public voxstore::VolumeSource {
 public:
  SphereSource() { info_.dims = {32, 32, 32}; }
  const voxstore::VolumeInfo& info() const override { return info_; }
  voxstore::Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    auto* samples = static_cast<uint8_t*>(out);
    for (int64_t z = z_begin; z < z_begin + z_count; ++z)
      for (int64_t y = 0; y < info_.dims.y; ++y)
        for (int64_t x = 0; x < info_.dims.x; ++x) *samples++ = SphereValue(x, y, z);
    return voxstore::Status::Ok();
  }
  std::string Describe() const override { return "sphere 32x32x32"; }

 private:
  voxstore::VolumeInfo info_;
};

int Fail(const voxstore::Status& status) {
  std::cerr << "ingest_and_query: " << status.message() << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const bool temporary = argc < 2;
  const std::filesystem::path dir =
      temporary ? std::filesystem::temp_directory_path() / ("voxstore_example_" + std::to_string(::getpid()))
                : std::filesystem::path(argv[1]);
  auto store = voxstore::Store::Create(dir.string());
  if (!store.ok()) return Fail(store.status());

  SphereSource source;
  auto ingested = (*store)->Ingest(0, &source, voxstore::IngestOptions{});
  if (!ingested.ok()) return Fail(ingested.status());
  auto step = (*store)->OpenStep(0);
  if (!step.ok()) return Fail(step.status());

  voxstore::CountingMeshSink sink;
  voxstore::QueryStats stats;
  if (auto s = voxstore::QueryIsosurface(**step, 128, voxstore::QueryOptions{}, &sink, &stats); !s.ok()) return Fail(s);
  std::cout << "iso 128: " << stats.active_metacells << " active metacells, " << sink.triangles() << " triangles, "
            << sink.vertices() << " vertices\n";
  if (sink.triangles() == 0) return Fail(voxstore::Status::Corruption("the sphere's isosurface is empty"));

  // The box [14, 18)^3 around the centre, compared with the field it was made from.
  const voxstore::VoxelBox box{{14, 14, 14}, {18, 18, 18}};
  auto voxels = (*step)->ReadBox(box);
  if (!voxels.ok()) return Fail(voxels.status());
  std::vector<uint8_t> read(static_cast<size_t>((*voxels)->info().TotalBytes()));
  if (auto s = (*voxels)->ReadSlices(0, 4, read.data()); !s.ok()) return Fail(s);
  size_t i = 0;
  for (int64_t z = 14; z < 18; ++z)
    for (int64_t y = 14; y < 18; ++y)
      for (int64_t x = 14; x < 18; ++x, ++i)
        if (read[i] != SphereValue(x, y, z))
          return Fail(voxstore::Status::Corruption("voxel (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
                                                   std::to_string(z) + ") read back wrong"));
  std::cout << "read back " << read.size() << " voxels of " << box.lo[0] << ".." << box.hi[0] << "^3: ok\n";
  if (temporary) std::filesystem::remove_all(dir);
  return 0;
}
