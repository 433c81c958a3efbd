#include "solver/free_surface.hpp"

#include <algorithm>
#include <cmath>

#include "mps/pair_loop.hpp"

namespace mpsoil {

std::vector<params::ParamSpec> free_surface_params() {
  using params::between;
  using params::choice;
  using params::real;
  namespace u = units;
  return {
      choice("surface_detection", "asymmetry", {"number_density", "neighbor_count", "asymmetry"},
             "number_density: surface if n < beta n0; neighbor_count: surface if n < beta n0 or the "
             "neighbour count is below neighbor_threshold times the lattice count; asymmetry: surface if "
             "n < beta n0 and either |sum_j w_ij x_ij| / (n0 l0) > asymmetry_threshold (a one-sided "
             "neighbourhood) or n < sparse_threshold n0 (after Khayyer, Gotoh & Shao 2009)"),
      real("surface_threshold", u::kDimensionless, 0.97, between(0.5, 1.0),
           "beta of the number-density test"),
      real("neighbor_threshold", u::kDimensionless, 0.85, between(0.5, 1.0), "of the neighbour-count test"),
      real("asymmetry_threshold", u::kDimensionless, 0.2, between(0.0, 1.0),
           "of the asymmetry test; on the lattice a particle of the top row has 0.33 (R = 2.1 l0), one "
           "row below 0.015"),
      real("sparse_threshold", u::kDimensionless, 0.8, between(0.0, 1.0),
           "of the asymmetry test: below this n/n0 a particle is surface whatever its neighbourhood"),
  };
}

FreeSurfaceSettings read_free_surface_settings(const params::ParamValues& v) {
  FreeSurfaceSettings s;
  const std::string& mode = v.string("surface_detection");
  s.detection = mode == "number_density"   ? SurfaceDetection::NumberDensity
                : mode == "neighbor_count" ? SurfaceDetection::NeighborCount
                                           : SurfaceDetection::Asymmetry;
  s.surface_threshold = v.real("surface_threshold");
  s.neighbor_threshold = v.real("neighbor_threshold");
  s.asymmetry_threshold = v.real("asymmetry_threshold");
  s.sparse_threshold = v.real("sparse_threshold");
  return s;
}

std::size_t detect_free_surface(const ParticleSet& ps, const NeighborList& nl, const MpsConstants& c,
                                const FreeSurfaceSettings& settings, std::vector<std::uint8_t>& surface) {
  const std::size_t n = ps.size();
  surface.assign(n, 0);
  const double n_limit = settings.surface_threshold * c.n0_nd;
  const double sparse_limit = settings.sparse_threshold * c.n0_nd;
  const double count_limit = settings.neighbor_threshold * c.neighbours_nd;
  const double asym_limit = settings.asymmetry_threshold * c.n0_nd * c.spacing;
  const SurfaceDetection mode = settings.detection;
  for_each_row(n, nl, [&](std::size_t i, auto periodic) {
    if (!has_pressure(ps.role[i])) return;
    const double ni = ps.number_density[i];
    bool s = ni < n_limit;
    constexpr bool P = decltype(periodic)::value;
    if (mode == SurfaceDetection::NeighborCount && !s) {
      // The neighbour count sees a missing half-space that a compressed
      // number density can hide.
      int count = 0;
      for_each_neighbor<P>(ps, nl, i, c.r_nd, [&](std::uint32_t, auto...) { ++count; });
      s = count < count_limit;
    } else if (mode == SurfaceDetection::Asymmetry && s && ni >= sparse_limit) {
      double ax = 0, ay = 0, az = 0;
      for_each_pair<P>(ps, nl, i, c.r_nd, [&](std::uint32_t, double dx, double dy, double dz, double, double w) {
        ax += w * dx;
        ay += w * dy;
        az += w * dz;
      });
      s = ax * ax + ay * ay + az * az > asym_limit * asym_limit;
    }
    surface[i] = s ? 1 : 0;
  });
  return static_cast<std::size_t>(std::count(surface.begin(), surface.end(), std::uint8_t{1}));
}

}  // namespace mpsoil
