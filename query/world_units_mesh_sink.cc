// NewWorldUnitsMeshSink (voxstore/query.h): the mesh through the source's voxel-to-world affine.
#include <cmath>
#include <utility>
#include <vector>

#include "voxstore/query.h"

namespace voxstore {
namespace {

using Affine = std::array<double, 12>;  // 3 × 4, row-major

double Determinant(const Affine& a) {
  return a[0] * (a[5] * a[10] - a[6] * a[9]) - a[1] * (a[4] * a[10] - a[6] * a[8]) +
         a[2] * (a[4] * a[9] - a[5] * a[8]);
}

// The linear part's inverse transpose, up to the factor 1/det (normals are renormalised anyway):
// the cofactor matrix, row-major 3 × 3.
std::array<double, 9> Cofactors(const Affine& a) {
  return {a[5] * a[10] - a[6] * a[9], a[6] * a[8] - a[4] * a[10], a[4] * a[9] - a[5] * a[8],
          a[2] * a[9] - a[1] * a[10], a[0] * a[10] - a[2] * a[8], a[1] * a[8] - a[0] * a[9],
          a[1] * a[6] - a[2] * a[5], a[2] * a[4] - a[0] * a[6], a[0] * a[5] - a[1] * a[4]};
}

class WorldUnitsMeshSink final : public MeshSink {
 public:
  WorldUnitsMeshSink(MeshSink* inner, const Affine& a)
      : inner_(inner), a_(a), normal_matrix_(Cofactors(a)), mirrored_(Determinant(a) < 0) {}

  Status AddVertices(std::span<const float> positions, std::span<const float> normals) override {
    positions_.resize(positions.size());
    for (size_t v = 0; v + 2 < positions.size(); v += 3) {
      const double p[3] = {positions[v], positions[v + 1], positions[v + 2]};
      for (size_t row = 0; row < 3; ++row) {
        const double* m = &a_[row * 4];
        positions_[v + row] = static_cast<float>(m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3]);
      }
    }
    normals_.resize(normals.size());
    for (size_t v = 0; v + 2 < normals.size(); v += 3) {
      double n[3];
      for (size_t row = 0; row < 3; ++row) {
        const double* m = &normal_matrix_[row * 3];
        n[row] = m[0] * normals[v] + m[1] * normals[v + 1] + m[2] * normals[v + 2];
      }
      const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      const double scale = length > 0 ? (mirrored_ ? -1 : 1) / length : 0;  // the cofactors carry det's sign
      for (size_t row = 0; row < 3; ++row) normals_[v + row] = static_cast<float>(n[row] * scale);
    }
    return inner_->AddVertices(positions_, normals_);
  }

  Status AddTriangles(std::span<const uint32_t> indices) override {
    if (!mirrored_) return inner_->AddTriangles(indices);
    triangles_.assign(indices.begin(), indices.end());
    for (size_t t = 0; t + 2 < triangles_.size(); t += 3) std::swap(triangles_[t + 1], triangles_[t + 2]);
    return inner_->AddTriangles(triangles_);
  }

  Status Finish() override { return inner_->Finish(); }

 private:
  MeshSink* inner_;
  Affine a_;
  std::array<double, 9> normal_matrix_;
  bool mirrored_;
  std::vector<float> positions_, normals_;  // the last piece, transformed
  std::vector<uint32_t> triangles_;
};

}  // namespace

Result<std::unique_ptr<MeshSink>> NewWorldUnitsMeshSink(MeshSink* inner, const std::array<double, 12>& voxel_to_world) {
  const double det = Determinant(voxel_to_world);
  if (!std::isfinite(det) || det == 0) {
    return Status::InvalidArgument("world units: the voxel-to-world affine is singular");
  }
  return std::unique_ptr<MeshSink>(std::make_unique<WorldUnitsMeshSink>(inner, voxel_to_world));
}

}  // namespace voxstore
