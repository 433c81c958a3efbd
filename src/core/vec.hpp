#pragma once
// Small fixed-size vector used at interfaces (geometry, scenario). Hot loops
// work on the structure-of-arrays in ParticleSet instead. In 2-D the third
// component is zero and ignored, so one code path serves both dimensions.
#include <array>
#include <cmath>
#include <span>

namespace mpsoil {

using Vec3 = std::array<double, 3>;

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
// The first (up to) three values as a vector; missing components are 0
// (a 2-D point or direction read from a scenario).
inline Vec3 to_vec3(std::span<const double> v) {
  Vec3 r{0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < v.size() && i < 3; ++i) r[i] = v[i];
  return r;
}

}  // namespace mpsoil
