#include "solver/pressure_gradient.hpp"

#include <algorithm>
#include <cmath>

#include "mps/pair_loop.hpp"
#include "solver/particle_properties.hpp"
#include "solver/pressure_step.hpp"

namespace mpsoil {

namespace {
// The corrective matrix's determinant, relative to the lattice value
// (1/d)^d, below which the inverse is not used.
constexpr double kMinRelativeDeterminant = 0.5;

struct Sym3 {
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
};

// Inverse of the moment matrix in d dimensions; false if it is too
// one-sided to invert safely.
bool invert(const Sym3& m, int d, Sym3& inv) {
  if (d == 2) {
    const double det = m.xx * m.yy - m.xy * m.xy;
    if (!(det >= kMinRelativeDeterminant * 0.25)) return false;
    inv = {m.yy / det, m.xx / det, 0.0, -m.xy / det, 0.0, 0.0};
    return true;
  }
  const double c_xx = m.yy * m.zz - m.yz * m.yz;
  const double c_xy = m.xz * m.yz - m.xy * m.zz;
  const double c_xz = m.xy * m.yz - m.xz * m.yy;
  const double det = m.xx * c_xx + m.xy * c_xy + m.xz * c_xz;
  if (!(det >= kMinRelativeDeterminant / 27.0)) return false;
  inv.xx = c_xx / det;
  inv.xy = c_xy / det;
  inv.xz = c_xz / det;
  inv.yy = (m.xx * m.zz - m.xz * m.xz) / det;
  inv.yz = (m.xy * m.xz - m.xx * m.yz) / det;
  inv.zz = (m.xx * m.yy - m.xy * m.xy) / det;
  return true;
}
}  // namespace

void pressure_gradient(const ParticleSet& ps, const NeighborList& nl, const MpsConstants& c, GradientForm form,
                       std::span<const double> density, std::vector<double>& gx, std::vector<double>& gy,
                       std::vector<double>& gz) {
  const std::size_t n = ps.size();
  gx.assign(n, 0.0);
  gy.assign(n, 0.0);
  gz.assign(n, 0.0);
  const bool corrected = form == GradientForm::Corrected;
  const bool weighted = !density.empty();
  for_each_row(n, nl, [&](std::size_t i, auto periodic) {
    if (ps.role[i] != ParticleRole::Fluid) return;
    constexpr bool P = decltype(periodic)::value;
    double p_min = ps.pressure[i];
    Sym3 m;
    for_each_pair<P>(ps, nl, i, c.r_nd, [&](std::uint32_t j, double dx, double dy, double dz, double r2, double w) {
      if (!has_pressure(ps.role[j])) return;
      p_min = std::min(p_min, ps.pressure[j]);
      if (!corrected) return;
      const double f = w / r2;
      m.xx += f * dx * dx;
      m.yy += f * dy * dy;
      m.zz += f * dz * dz;
      m.xy += f * dx * dy;
      m.xz += f * dx * dz;
      m.yz += f * dy * dz;
    });
    double sx = 0, sy = 0, sz = 0;
    for_each_pair<P>(ps, nl, i, c.r_nd, [&](std::uint32_t j, double dx, double dy, double dz, double r2, double w) {
      if (!has_pressure(ps.role[j])) return;
      double f = (ps.pressure[j] - p_min) / r2 * w;
      if (weighted) f *= pair_density_ratio(density[i], density[j]);
      sx += f * dx;
      sy += f * dy;
      sz += f * dz;
    });
    Sym3 inv;
    if (corrected) {
      const double s = 1.0 / c.n0_nd;
      m = {m.xx * s, m.yy * s, m.zz * s, m.xy * s, m.xz * s, m.yz * s};
    }
    if (corrected && invert(m, c.dimension, inv)) {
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
