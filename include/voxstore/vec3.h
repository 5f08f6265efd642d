// Vec3: a 3-vector of doubles — voxel-space points and directions of cameras and rays.
// Plain value type; thread-safe.
#pragma once

#include <cmath>

namespace voxstore {

struct Vec3 {
  double x = 0, y = 0, z = 0;

  double operator[](int a) const { return a == 0 ? x : a == 1 ? y : z; }
  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  bool operator==(const Vec3&) const = default;
};

inline double Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double Length(const Vec3& a) { return std::sqrt(Dot(a, a)); }
inline Vec3 Normalize(const Vec3& a) { return a * (1.0 / Length(a)); }

}  // namespace voxstore
