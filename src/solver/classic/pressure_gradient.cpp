#include "solver/classic/pressure_gradient.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mps/moment_matrix.hpp"
#include "mps/pair_loop.hpp"
#include "solver/classic/pressure_step.hpp"
#include "solver/particle_properties.hpp"

namespace mpsoil {

namespace {
struct Pair {
  std::uint32_t j;
  double dx, dy, dz, w_over_r2;
};
}  // namespace

void pressure_gradient(const ParticleSet& ps, const NeighborList& nl, const MpsConstants& c,
                       GradientForm form, double correction_threshold, std::span<const double> density,
                       std::vector<double>& gx, std::vector<double>& gy, std::vector<double>& gz) {
  const std::size_t n = ps.size();
  // Every row writes its entry, the zero of a wall row included, so that the
  // arrays are not zeroed first on one thread (resize keeps what is there).
  gx.resize(n);
  gy.resize(n);
  gz.resize(n);
  const bool corrected = form == GradientForm::Corrected;
  const bool weighted = !density.empty();
  for_each_row(n, nl, [&](std::size_t i, auto periodic) {
    if (ps.role[i] != ParticleRole::Fluid) {
      gx[i] = gy[i] = gz[i] = 0.0;
      return;
    }
    constexpr bool P = decltype(periodic)::value;
    double p_min = ps.pressure[i];
    Sym3 m;
    // The second sum needs p_min of all pairs first; the pairs are kept
    // from the first pass so that it does not search the neighbour list and
    // take the square roots again (the gradient was 13 % of a 2-D step).
    thread_local std::vector<Pair> pairs;
    pairs.clear();
    for_each_pair<P>(ps, nl, i, c.r_nd,
                     [&](std::uint32_t j, double dx, double dy, double dz, double r2, double w) {
                       if (!has_pressure(ps.role[j])) return;
                       p_min = std::min(p_min, ps.pressure[j]);
                       // One division a pair, shared by both sums.
                       const double f = w / r2;
                       pairs.push_back({j, dx, dy, dz, f});
                       if (!corrected) return;
                       m.add_outer(f, dx, dy, dz);
                     });
    double sx = 0, sy = 0, sz = 0;
    for (const Pair& q : pairs) {
      double f = (ps.pressure[q.j] - p_min) * q.w_over_r2;
      if (weighted) f *= pair_density_ratio(density[i], density[q.j]);
      sx += f * q.dx;
      sy += f * q.dy;
      sz += f * q.dz;
    }
    Sym3 inv;
    if (corrected) {
      const double s = 1.0 / c.n0_nd;
      m = {m.xx * s, m.yy * s, m.zz * s, m.xy * s, m.xz * s, m.yz * s};
    }
    // Relative to the lattice determinant (1/d)^d.
    const double min_det = c.dimension == 2 ? correction_threshold * 0.25 : correction_threshold / 27.0;
    if (corrected && invert_moment(m, c.dimension, min_det, inv)) {
      const double s = 1.0 / c.n0_nd;
      gx[i] = s * (inv.xx * sx + inv.xy * sy + inv.xz * sz);
      gy[i] = s * (inv.xy * sx + inv.yy * sy + inv.yz * sz);
      gz[i] = s * (inv.xz * sx + inv.yz * sy + inv.zz * sz);
    } else {
      gx[i] = c.grad_coef * sx;
      gy[i] = c.grad_coef * sy;
      gz[i] = c.grad_coef * sz;
    }
  });
}

}  // namespace mpsoil
