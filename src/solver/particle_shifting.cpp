#include "solver/particle_shifting.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "mps/pair_loop.hpp"

namespace mpsoil {

double ParticleShifting::apply(ParticleSet& ps, const NeighborList& nl, const MpsConstants& c,
                               const ShiftingSettings& s, const std::vector<std::uint8_t>& surface) {
  const std::size_t n = ps.size();
  // Every row writes its shift (zero where there is none): no serial clear.
  dx_.resize(n);
  dy_.resize(n);
  dz_.resize(n);
  const double coef = -s.coefficient * c.spacing * c.spacing * c.grad_coef;
  for_each_row(n, nl, [&](std::size_t i, auto periodic) {
    if (!moves(ps, surface, i)) {
      dx_[i] = dy_[i] = dz_[i] = 0.0;
      return;
    }
    constexpr bool P = decltype(periodic)::value;
    double gx = 0, gy = 0, gz = 0;  // sum x w / r^2
    double ax = 0, ay = 0, az = 0;  // sum x w: points into the fluid
    double bx = 0, by = 0, bz = 0;  // sum x w over other fluids: points across the interface
    bool near_surface = false, near_interface = false;
    for_each_pair<P>(ps, nl, i, c.r_nd,
                     [&](std::uint32_t j, double rx, double ry, double rz, double r2, double w) {
                       // One division a pair, not three: the divider's throughput bounds this loop.
                       const double f = w / r2;
                       gx += rx * f;
                       gy += ry * f;
                       gz += rz * f;
                       ax += rx * w;
                       ay += ry * w;
                       az += rz * w;
                       near_surface = near_surface || surface[j];
                       if (ps.material[j] != ps.material[i] && ps.role[j] == ParticleRole::Fluid) {
                         near_interface = true;
                         bx += rx * w;
                         by += ry * w;
                         bz += rz * w;
                       }
                     });
    double sx = coef * gx, sy = coef * gy, sz = coef * gz;
    // Only along the free surface and along an interface between two
    // materials: a shift across either would carry particles out of the
    // fluid or into the other material (spurious mixing).
    const auto drop_component = [&](double nx, double ny, double nz) {
      const double n2 = nx * nx + ny * ny + nz * nz;
      if (n2 <= 0.0) return;
      const double along = (sx * nx + sy * ny + sz * nz) / n2;
      sx -= along * nx;
      sy -= along * ny;
      sz -= along * nz;
    };
    if (near_surface) drop_component(ax, ay, az);
    if (near_interface) drop_component(bx, by, bz);
    const double len = std::sqrt(sx * sx + sy * sy + sz * sz);
    if (len > s.max_shift) {
      const double f = s.max_shift / len;
      sx *= f;
      sy *= f;
      sz *= f;
    }
    dx_[i] = sx;
    dy_[i] = sy;
    dz_[i] = sz;
  });
  const bool three_d = c.dimension == 3;
  const double largest = parallel_max(n, [&](std::size_t i) {
    if (ps.role[i] != ParticleRole::Fluid) return 0.0;
    ps.x[i] += dx_[i];
    ps.y[i] += dy_[i];
    if (three_d) ps.z[i] += dz_[i];
    return dx_[i] * dx_[i] + dy_[i] * dy_[i] + dz_[i] * dz_[i];
  });
  return std::sqrt(largest);
}

void ParticleShifting::moving_rows(const ParticleSet& ps, const std::vector<std::uint8_t>& surface,
                                   std::vector<std::uint8_t>& rows) {
  rows.resize(ps.size());
  parallel_for(ps.size(), [&](std::size_t i) { rows[i] = moves(ps, surface, i) ? 1 : 0; });
}

}  // namespace mpsoil
