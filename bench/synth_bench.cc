// synth_bench: how fast the procedural generators compute, with the output discarded (no disk).
//
//   synth_bench [--kind rmi] [--dims 1024,1024,1024] [--type uint8] [--timestep 250] [--threads 0]
//               [--slab-mb 64]
//
// Reads the whole volume slab by slab from MakeProceduralSource() into one reused buffer and
// prints one JSON line: setup seconds (making the source; rmi computes its interface then),
// generation seconds, MB/s and a hash of the bytes (XXH3 of the per-slab XXH3s), so that a faster
// but different generator is caught.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "storage/base/checksum.h"
#include "storage/procedural/procedural_source.h"

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "synth_bench: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  voxstore::ProceduralSpec spec;
  spec.kind = "rmi";
  spec.dims = {1024, 1024, 1024};
  spec.timestep = 250;
  int64_t slab_mb = 64;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--kind") {
      spec.kind = value;
    } else if (flag == "--dims") {
      auto dims = voxstore::ParseDims(value);
      if (!dims.ok()) return Fail(dims.status().message());
      spec.dims = *dims;
    } else if (flag == "--type") {
      auto type = voxstore::ParseScalarType(value);
      if (!type) return Fail("--type '" + value + "': expected uint8, uint16, int16 or float32");
      spec.type = *type;
    } else if (flag == "--timestep") {
      spec.timestep = std::atoi(value.c_str());
    } else if (flag == "--threads") {
      spec.threads = std::atoi(value.c_str());
    } else if (flag == "--slab-mb") {
      slab_mb = std::max(1, std::atoi(value.c_str()));
    } else {
      return Fail("unknown flag " + flag);
    }
  }
  const auto setup_start = Clock::now();
  auto source = voxstore::MakeProceduralSource(spec);
  if (!source.ok()) return Fail(source.status().message());
  const double setup = SecondsSince(setup_start);
  const voxstore::VolumeInfo& info = (*source)->info();
  const int64_t slab = std::clamp<int64_t>((slab_mb << 20) / info.SliceBytes(), 1, info.dims.z);
  std::vector<char> buffer(static_cast<size_t>(slab * info.SliceBytes()));
  std::vector<uint64_t> hashes;
  const auto start = Clock::now();
  for (int64_t z = 0; z < info.dims.z; z += slab) {
    const int64_t count = std::min(slab, info.dims.z - z);
    const voxstore::Status s = (*source)->ReadSlices(z, count, buffer.data());
    if (!s.ok()) return Fail(s.message());
    hashes.push_back(voxstore::Checksum64(buffer.data(), static_cast<size_t>(count * info.SliceBytes())));
  }
  const double seconds = SecondsSince(start);
  const double mb = static_cast<double>(info.TotalBytes()) / 1e6;
  std::printf(
      "{\"name\":\"synth_compute\",\"source\":\"%s\",\"bytes\":%lld,\"setup_seconds\":%.3f,\"seconds\":%.3f,"
      "\"mb_per_s\":%.1f,\"hash\":\"%016llx\"}\n",
      (*source)->Describe().c_str(), static_cast<long long>(info.TotalBytes()), setup, seconds, mb / seconds,
      static_cast<unsigned long long>(voxstore::Checksum64(hashes.data(), hashes.size() * sizeof(uint64_t))));
  return 0;
}
