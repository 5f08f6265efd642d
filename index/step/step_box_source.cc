#include "index/step/step_box_source.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "storage/metacell/metacell_record.h"

namespace voxstore::index {
namespace {

class StepBoxSource final : public VolumeSource {
 public:
  StepBoxSource(std::shared_ptr<const StepMetacells> step, const VoxelBox& box)
      : step_(std::move(step)), box_(box), m_(step_->grid.m()) {
    info_ = step_->info;
    info_.dims = {box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]};
  }

  const VolumeInfo& info() const override { return info_; }
  std::string Describe() const override {
    return "box " + Corner(box_.lo) + ":" + Corner(box_.hi) + " of time step " + std::to_string(step_->timestep) +
           " of store " + step_->store;
  }

  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    const int64_t z0 = box_.lo[2] + z_begin, z1 = z0 + z_count;
    for (int64_t z = z0; z < z1;) {
      const int64_t layer = Cube(z, 2);
      const int64_t end = std::min(z1, layer + 1 < step_->grid.counts().z ? (layer + 1) * m_ : z1);
      VOXSTORE_RETURN_IF_ERROR(ReadLayer(layer, z, end, static_cast<char*>(out) + (z - z0) * info_.SliceBytes()));
      z = end;
    }
    return Status::Ok();
  }

 private:
  static std::string Corner(const std::array<int64_t, 3>& c) {
    return std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]);
  }
  // The metacell coordinate holding voxel coordinate v along `axis` (the last vertex of the volume
  // lies in the last metacell).
  int64_t Cube(int64_t v, int axis) const {
    const Dims g = step_->grid.counts();
    const int64_t count = axis == 0 ? g.x : axis == 1 ? g.y : g.z;
    return std::min(v / m_, count - 1);
  }

  // Fills slices [z0, z1) of the box (all inside metacell layer `layer`) into `out`.
  Status ReadLayer(int64_t layer, int64_t z0, int64_t z1, char* out) const {
    const int64_t a0 = Cube(box_.lo[0], 0), a1 = Cube(box_.hi[0] - 1, 0);
    const int64_t b0 = Cube(box_.lo[1], 1), b1 = Cube(box_.hi[1] - 1, 1);
    std::vector<uint32_t> ids;
    for (int64_t b = b0; b <= b1; ++b)
      for (int64_t a = a0; a <= a1; ++a) ids.push_back(step_->grid.Id(a, b, layer));
    const size_t sample = ScalarSize(info_.type);
    const int64_t w = info_.dims.x, h = info_.dims.y, side = m_ + 1;
    return step_->ReadMetacells(ids, [&](uint32_t id, const char* record) -> Status {
      const auto c = step_->grid.Coords(id);
      // The box's voxels inside this metacell (its last vertex plane only where no next metacell has it).
      const int64_t x0 = std::max(box_.lo[0], c[0] * m_), x1 = std::min(box_.hi[0], c[0] == a1 ? box_.hi[0] : (c[0] + 1) * m_);
      const int64_t y0 = std::max(box_.lo[1], c[1] * m_), y1 = std::min(box_.hi[1], c[1] == b1 ? box_.hi[1] : (c[1] + 1) * m_);
      char constant[sizeof(double)];
      if (record == nullptr) {
        VisitScalarType(info_.type, [&]<typename T>() {
          const T v = static_cast<T>(step_->range(id).vmin);
          std::memcpy(constant, &v, sizeof v);
        });
      }
      const char* values = record == nullptr ? nullptr : record + MetacellGrid::ValuesOffset(info_.type);
      for (int64_t z = z0; z < z1; ++z) {
        for (int64_t y = y0; y < y1; ++y) {
          char* row = out + (((z - z0) * h + (y - box_.lo[1])) * w + (x0 - box_.lo[0])) * static_cast<int64_t>(sample);
          if (record == nullptr) {
            for (int64_t x = x0; x < x1; ++x) std::memcpy(row + (x - x0) * sample, constant, sample);
            continue;
          }
          const int64_t local = (x0 - c[0] * m_) + side * ((y - c[1] * m_) + side * (z - layer * m_));
          std::memcpy(row, values + local * static_cast<int64_t>(sample), static_cast<size_t>(x1 - x0) * sample);
          ToNativeEndian(row, static_cast<size_t>(x1 - x0), sample, Endian::kLittle);
        }
      }
      return Status::Ok();
    });
  }

  std::shared_ptr<const StepMetacells> step_;
  VoxelBox box_;
  int64_t m_;
  VolumeInfo info_;
};

}  // namespace

Result<std::unique_ptr<VolumeSource>> NewStepBoxSource(std::shared_ptr<const StepMetacells> step,
                                                       const VoxelBox& box) {
  const Dims& d = step->info.dims;
  const int64_t dims[3] = {d.x, d.y, d.z};
  for (int i = 0; i < 3; ++i) {
    if (box.lo[i] < 0 || box.lo[i] >= box.hi[i] || box.hi[i] > dims[i]) {
      return Status::InvalidArgument("box " + std::to_string(box.lo[0]) + "," + std::to_string(box.lo[1]) + "," +
                                     std::to_string(box.lo[2]) + ":" + std::to_string(box.hi[0]) + "," +
                                     std::to_string(box.hi[1]) + "," + std::to_string(box.hi[2]) +
                                     ": expected 0 <= lo < hi <= " + DimsToString(d) + " on every axis");
    }
  }
  return std::unique_ptr<VolumeSource>(new StepBoxSource(std::move(step), box));
}

}  // namespace voxstore::index
