// "marschner-lobb": the Marschner–Lobb test signal on [−1, 1]^3 (procedural_source.h).
#include <cmath>
#include <numbers>

#include "storage/procedural/field_source.h"
#include "storage/procedural/procedural_kinds.h"

namespace voxstore::procedural {
namespace {

class MarschnerLobbSource final : public FieldSource {
 public:
  explicit MarschnerLobbSource(const ProceduralSpec& spec)
      : FieldSource(SpecInfo(spec), spec.threads, SpecDescription(spec)) {}

 protected:
  void FillRow(int64_t y, int64_t z, float* row) const override {
    constexpr double kPi = std::numbers::pi;
    const Dims& d = info().dims;
    const double sy = Coordinate(y, d.y), sz = Coordinate(z, d.z);
    const double slab = 1 - std::sin(kPi * sz / 2);
    for (int64_t x = 0; x < d.x; ++x) {
      const double sx = Coordinate(x, d.x);
      const double r = std::sqrt(sx * sx + sy * sy);
      const double radial = std::cos(2 * kPi * kMarschnerLobbFm * std::cos(kPi * r / 2));
      row[x] =
          static_cast<float>((slab + kMarschnerLobbAlpha * (1 + radial)) / (2 * (1 + kMarschnerLobbAlpha)));
    }
  }

 private:
  // Voxel i of n along an axis → −1 + 2i / (n − 1).
  static double Coordinate(int64_t i, int64_t n) {
    return -1 + 2 * static_cast<double>(i) / static_cast<double>(n - 1);
  }
};

}  // namespace

std::unique_ptr<VolumeSource> NewMarschnerLobbSource(const ProceduralSpec& spec) {
  return std::make_unique<MarschnerLobbSource>(spec);
}

}  // namespace voxstore::procedural
