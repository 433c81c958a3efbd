#include "geometry/nozzle.hpp"

#include <algorithm>
#include <cmath>

namespace mpsoil {

namespace {
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
}  // namespace

std::vector<Vec3> exit_basis(const Vec3& direction, int dimension) {
  if (dimension == 2) return {Vec3{-direction[1], direction[0], 0.0}};
  int least = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(direction[a]) < std::abs(direction[least])) least = a;
  Vec3 axis{0, 0, 0};
  axis[least] = 1.0;
  Vec3 t1 = cross(axis, direction);
  t1 = (1.0 / norm(t1)) * t1;
  return {t1, cross(direction, t1)};
}

std::vector<Vec3> exit_offsets(const Vec3& direction, double diameter, double spacing, int dimension) {
  const std::vector<Vec3> basis = exit_basis(direction, dimension);
  const long m = std::max(1L, std::lround(diameter / spacing));
  const double first = -0.5 * static_cast<double>(m - 1);  // lattice index of the first point, centred
  const double r2 = 0.25 * diameter * diameter * (1.0 + 1e-12);
  std::vector<Vec3> out;
  const long m2 = dimension == 3 ? m : 1;
  for (long i = 0; i < m; ++i)
    for (long j = 0; j < m2; ++j) {
      const double a = (first + static_cast<double>(i)) * spacing;
      const double b = dimension == 3 ? (first + static_cast<double>(j)) * spacing : 0.0;
      if (dimension == 3 && a * a + b * b > r2) continue;
      Vec3 p = a * basis[0];
      if (dimension == 3) p = p + b * basis[1];
      out.push_back(p);
    }
  return out;
}

}  // namespace mpsoil
