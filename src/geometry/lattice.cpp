#include "geometry/lattice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace mpsoil {

void validate(const Lattice& lattice) {
  if (lattice.dimension != 2 && lattice.dimension != 3)
    throw InputError(fmt::format("lattice: dimension must be 2 or 3, got {}", lattice.dimension));
  if (!std::isfinite(lattice.spacing) || lattice.spacing <= 0.0)
    throw InputError(fmt::format("lattice: spacing must be a positive number, got {}", lattice.spacing));
  for (int a = 0; a < lattice.dimension; ++a)
    if (!std::isfinite(lattice.origin[static_cast<std::size_t>(a)]))
      throw InputError("lattice: origin must be finite");
}

namespace {
// Index of the first lattice point at or above coordinate b (with tolerance).
std::int64_t first_index_at_or_above(const Lattice& lattice, int axis, double b) {
  const double t = (b - lattice.origin[static_cast<std::size_t>(axis)]) / lattice.spacing - 0.5;
  // 2^52: beyond this the index itself is no longer exact in a double.
  constexpr double kMaxIndex = 4503599627370496.0;
  if (!std::isfinite(t) || std::abs(t) > kMaxIndex)
    throw InputError(
        fmt::format("lattice: coordinate {} is too far from the origin for spacing {}", b, lattice.spacing));
  const double eps = kLatticeEpsilon * std::max(1.0, std::abs(t));
  return static_cast<std::int64_t>(std::ceil(t - eps));
}
}  // namespace

LatticeRange lattice_range(const Lattice& lattice, int axis, double lo, double hi) {
  validate(lattice);
  if (axis < 0 || axis >= lattice.dimension)
    throw std::invalid_argument(
        fmt::format("lattice_range: axis {} outside dimension {}", axis, lattice.dimension));
  LatticeRange r;
  r.first = first_index_at_or_above(lattice, axis, lo);
  r.last = first_index_at_or_above(lattice, axis, hi) - 1;
  return r;
}

LatticeBlock lattice_block(const Lattice& lattice, const Vec3& lo, const Vec3& hi) {
  LatticeBlock b;
  double points = 1.0;  // in floating point: the integer product can overflow
  for (int a = 0; a < 3; ++a) {
    const auto s = static_cast<std::size_t>(a);
    b.range[s] = a < lattice.dimension ? lattice_range(lattice, a, lo[s], hi[s]) : LatticeRange{0, 0};
    points *= static_cast<double>(std::max<std::int64_t>(0, b.range[s].count()));
  }
  // Particle ids and matrix rows are 32-bit; far fewer fit in any memory.
  if (points > kMaxLatticePoints)
    throw InputError(
        fmt::format("a box of {:.4g} x {:.4g}{} m at spacing {:g} m holds {:.3g} lattice points; at most "
                    "{:.3g} particles are possible (about 600 bytes each): use a larger "
                    "particle_spacing or a smaller body",
                    hi[0] - lo[0], hi[1] - lo[1],
                    lattice.dimension == 3 ? fmt::format(" x {:.4g}", hi[2] - lo[2]) : std::string(),
                    lattice.spacing, points, kMaxLatticePoints));
  return b;
}

std::vector<Vec3> lattice_points(const Lattice& lattice, const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(lattice_block(lattice, lo, hi).count()));
  for_each_lattice_point(lattice, lo, hi, [&](const Vec3& p) { out.push_back(p); });
  return out;
}

}  // namespace mpsoil
