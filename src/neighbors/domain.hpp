#pragma once
// The simulation box as the neighbour search sees it. Only periodic axes need
// a box: on them particles leaving through one face re-enter through the
// opposite one (channel flows), and every displacement between two particles
// is taken to the nearest periodic image. Non-periodic axes are unbounded for
// the search, which covers the particles' own bounding box on them.
#include <array>
#include <cmath>
#include <cstddef>

#include "core/vec.hpp"

namespace mpsoil {

struct Domain {
  Vec3 lo{0.0, 0.0, 0.0};  // [m]
  Vec3 hi{0.0, 0.0, 0.0};  // [m]; on periodic axes the period is hi - lo
  std::array<bool, 3> periodic{false, false, false};

  double period(int axis) const { return hi[static_cast<std::size_t>(axis)] - lo[static_cast<std::size_t>(axis)]; }
};

// Nearest-image displacement on an axis of period L: the result lies in
// [-L/2, L/2]. nearbyint rather than a branch on |d| > L/2 because a particle
// that has not been wrapped back into the box yet may be several periods away.
inline double minimum_image(double d, double period) { return d - period * std::nearbyint(d / period); }

// Maps a coordinate on a periodic axis back into [lo, lo + period). Callers
// that move particles use it to keep them inside the box; the search itself
// does not need wrapped positions.
inline double wrap_coordinate(double x, double lo, double period) {
  double t = x - period * std::floor((x - lo) / period);
  // Rounding can land exactly on the upper face (that point belongs to lo)
  // or a hair below lo; both are the face at lo.
  if (t >= lo + period || t < lo) t = lo;
  return t;
}

// Minimum-image convention prepared for hot loops: the per-axis flags and
// periods are resolved once, so a pair costs one branch when nothing is
// periodic. Default-constructed, it changes nothing.
struct MinimumImage {
  std::array<bool, 3> periodic{false, false, false};
  std::array<double, 3> period{0.0, 0.0, 0.0};
  bool any = false;

  MinimumImage() = default;
  explicit MinimumImage(const Domain& d) {
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(a);
      periodic[k] = d.periodic[k];
      period[k] = d.periodic[k] ? d.period(a) : 0.0;
      any = any || d.periodic[k];
    }
  }

  // Takes (dx, dy, dz) = x_j - x_i to the nearest image on periodic axes.
  void apply(double& dx, double& dy, double& dz) const {
    if (!any) return;
    if (periodic[0]) dx = minimum_image(dx, period[0]);
    if (periodic[1]) dy = minimum_image(dy, period[1]);
    if (periodic[2]) dz = minimum_image(dz, period[2]);
  }
};

}  // namespace mpsoil
