#include "solver/classic/viscosity_step.hpp"

#include <algorithm>

#include "core/parallel.hpp"
#include "mps/pair_loop.hpp"

namespace mpsoil {

namespace {
constexpr std::uint32_t kNoRow = 0xffffffffu;

// Which neighbours a fluid particle exchanges viscous stress with: fluid
// particles, and the wall and dummy particles of no-slip bodies. Dummy
// particles take part because the Laplacian radius reaches past the first
// wall layer, and without them a no-slip wall would be a partial one.
inline bool viscous_partner(const ParticleSet& ps, const ParticleProperties& props, std::uint32_t j) {
  return ps.role[j] == ParticleRole::Fluid || props.no_slip[j];
}
}  // namespace

double explicit_viscosity_limit(const MpsConstants& c, double density, double viscosity) {
  if (viscosity <= 0.0) return std::numeric_limits<double>::infinity();
  return density * c.spacing * c.spacing / (2.0 * c.dimension * viscosity);
}

SolveStats ViscosityStep::apply(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props,
                                const MpsConstants& c, const Vec3& gravity, double dt, bool implicit,
                                const LinearSolveSettings& solve) {
  if (implicit) return apply_implicit(ps, nl, props, c, gravity, dt, solve);
  apply_explicit(ps, nl, props, c, gravity, dt);
  return SolveStats{};
}

void ViscosityStep::apply_explicit(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props,
                                   const MpsConstants& c, const Vec3& g, double dt) {
  const std::size_t n = ps.size();
  // Only the fluid rows are written, and only they are read below.
  ax_.resize(n);
  ay_.resize(n);
  az_.resize(n);
  for_each_row(n, nl, [&](std::size_t i, auto periodic) {
    if (ps.role[i] != ParticleRole::Fluid) return;
    double sx = 0, sy = 0, sz = 0;
    const double eta_i = props.viscosity[i];
    for_each_pair<decltype(periodic)::value>(
        ps, nl, i, c.r_lap, [&](std::uint32_t j, double dx, double dy, double dz, double, double w) {
          if (!viscous_partner(ps, props, j)) return;
          const bool fluid = ps.role[j] == ParticleRole::Fluid;
          const double k = pair_viscosity(eta_i, props.viscosity[j], fluid) * w *
                           (fluid ? 1.0 : wall_factor(ps, j, dx, dy, dz, c.spacing));
          sx += k * (ps.vx[j] - ps.vx[i]);
          sy += k * (ps.vy[j] - ps.vy[i]);
          sz += k * (ps.vz[j] - ps.vz[i]);
        });
    const double f = c.lap_coef / props.density[i];
    ax_[i] = g[0] + f * sx;
    ay_[i] = g[1] + f * sy;
    az_[i] = g[2] + f * sz;
  });
  const bool three_d = c.dimension == 3;
  parallel_for(n, [&](std::size_t i) {
    if (ps.role[i] != ParticleRole::Fluid) return;
    ps.vx[i] += dt * ax_[i];
    ps.vy[i] += dt * ay_[i];
    if (three_d) ps.vz[i] += dt * az_[i];
  });
}

SolveStats ViscosityStep::apply_implicit(ParticleSet& ps, const NeighborList& nl,
                                         const ParticleProperties& props, const MpsConstants& c,
                                         const Vec3& g, double dt, const LinearSolveSettings& solve) {
  const std::size_t n = ps.size();
  number_where(
      n, [&](std::size_t i) { return ps.role[i] == ParticleRole::Fluid; }, row_of_, particle_of_, kNoRow);
  const std::size_t rows = particle_of_.size();
  if (rows == 0) return {};

  // Row i: (rho_i/dt) u_i + k sum_j eta_ij w_ij (u_i - u_j) = (rho_i/dt) u_i^n + rho_i g,
  // with k = 2d/(n0 lambda); wall values move to the right-hand side. The
  // matrix is symmetric (eta_ij w_ij is) and diagonally dominant: SPD.
  matrix_.begin_assembly(rows, rows);
  for_each_row(rows, nl, [&](std::size_t r, auto periodic) {
    const std::size_t i = particle_of_[r];
    std::size_t count = 1;
    for_each_neighbor<decltype(periodic)::value>(ps, nl, i, c.r_lap, [&](std::uint32_t j, auto...) {
      if (row_of_[j] != kNoRow) ++count;
    });
    matrix_.set_row_size(r, count);
  });
  matrix_.finish_sizes();
  const std::size_t comps = static_cast<std::size_t>(c.dimension);
  rhs_.assign(rows * comps, 0.0);
  for_each_row(rows, nl, [&](std::size_t r, auto periodic) {
    const std::size_t i = particle_of_[r];
    auto cols = matrix_.row_cols_mut(r);
    auto vals = matrix_.row_vals_mut(r);
    const double eta_i = props.viscosity[i];
    const double rho_dt = props.density[i] / dt;
    double diag = rho_dt;
    double bx = rho_dt * ps.vx[i] + props.density[i] * g[0];
    double by = rho_dt * ps.vy[i] + props.density[i] * g[1];
    double bz = rho_dt * ps.vz[i] + props.density[i] * g[2];
    linear::CsrMatrix::RowWriter row(cols, vals, static_cast<linear::Index>(r));
    for_each_pair<decltype(periodic)::value>(
        ps, nl, i, c.r_lap, [&](std::uint32_t j, double dx, double dy, double dz, double, double w) {
          if (!viscous_partner(ps, props, j)) return;
          const bool fluid = ps.role[j] == ParticleRole::Fluid;
          const double a = c.lap_coef * pair_viscosity(eta_i, props.viscosity[j], fluid) * w *
                           (fluid ? 1.0 : wall_factor(ps, j, dx, dy, dz, c.spacing));
          diag += a;
          if (fluid) {
            row.add(row_of_[j], -a);
          } else {
            bx += a * ps.vx[j];
            by += a * ps.vy[j];
            bz += a * ps.vz[j];
          }
        });
    row.finish(diag);
    linear::CsrMatrix::sort_row(cols, vals);  // ascending columns, while the row is in cache
    rhs_[r] = bx;
    rhs_[rows + r] = by;
    if (comps == 3) rhs_[2 * rows + r] = bz;
  });

  SolveStats worst;
  sol_.resize(rows);
  std::vector<double>* comp[3] = {&ps.vx, &ps.vy, &ps.vz};
  for (std::size_t d = 0; d < comps; ++d) {
    for (std::size_t r = 0; r < rows; ++r) sol_[r] = (*comp[d])[particle_of_[r]];  // warm start: u^n
    const SolveStats s =
        solver_.solve(matrix_, std::span<const double>(rhs_.data() + d * rows, rows), sol_, solve,
                      /*reuse_setup=*/d > 0);
    if (!s.converged || s.iterations > worst.iterations) {
      if (worst.converged || !s.converged) worst = s;
    }
    for (std::size_t r = 0; r < rows; ++r) (*comp[d])[particle_of_[r]] = sol_[r];
  }
  return worst;
}

}  // namespace mpsoil
