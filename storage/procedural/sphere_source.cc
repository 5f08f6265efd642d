// "sphere": u(p) = 1 − |p − c| / R around the volume centre c, R = |c| (procedural_source.h).
#include <cmath>

#include "storage/procedural/field_source.h"
#include "storage/procedural/procedural_kinds.h"

namespace voxstore::procedural {
namespace {

class SphereSource final : public FieldSource {
 public:
  explicit SphereSource(const ProceduralSpec& spec)
      : FieldSource(SpecInfo(spec), spec.threads, SpecDescription(spec)),
        cx_((spec.dims.x - 1) / 2.0),
        cy_((spec.dims.y - 1) / 2.0),
        cz_((spec.dims.z - 1) / 2.0),
        inv_radius_(1 / std::sqrt(cx_ * cx_ + cy_ * cy_ + cz_ * cz_)) {}

 protected:
  void FillRow(int64_t y, int64_t z, float* row) const override {
    const double dy = static_cast<double>(y) - cy_, dz = static_cast<double>(z) - cz_;
    const double dyz2 = dy * dy + dz * dz;
    for (int64_t x = 0; x < info().dims.x; ++x) {
      const double dx = static_cast<double>(x) - cx_;
      row[x] = static_cast<float>(1 - std::sqrt(dx * dx + dyz2) * inv_radius_);
    }
  }

 private:
  const double cx_, cy_, cz_, inv_radius_;
};

}  // namespace

std::unique_ptr<VolumeSource> NewSphereSource(const ProceduralSpec& spec) {
  return std::make_unique<SphereSource>(spec);
}

}  // namespace voxstore::procedural
