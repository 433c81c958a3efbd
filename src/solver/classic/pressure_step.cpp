#include "solver/classic/pressure_step.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <utility>

#include "core/parallel.hpp"
#include "core/stopwatch.hpp"
#include "mps/pair_loop.hpp"
#include "solver/classic/pressure_gradient.hpp"
#include "solver/free_surface.hpp"

namespace mpsoil {

namespace {
constexpr std::uint32_t kNoRow = 0xffffffffu;
}  // namespace

SolveStats PressureStep::solve(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props,
                               const MpsConstants& c, const PressureSettings& settings, double dt,
                               double density_dt, const LinearSolveSettings& solve_settings) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = ps.size();
  surface_count_ = detect_free_surface(ps, nl, c, settings.surface, surface_);

  number_where(
      n, [&](std::size_t i) { return has_pressure(ps.role[i]) && !surface_[i]; }, row_of_, particle_of_,
      kNoRow);
  const std::size_t rows = particle_of_.size();
  parallel_for(n, [&](std::size_t i) {
    if (row_of_[i] == kNoRow) ps.pressure[i] = 0.0;
  });
  if (rows == 0) {
    t_assembly_ = seconds_since(t0);
    t_solve_ = 0;
    return {};
  }

  const bool mixed = settings.source == PressureSource::Mixed;
  // The density source with a stiffness step longer than dt splits its
  // error into the velocity divergence of u* and the rest (see the rhs).
  const double dts = std::max(dt, density_dt);
  const bool split_density = !mixed && dts > dt;
  if (mixed || split_density) {
    // Velocity divergence of u* (paper Eq. 7), over every neighbour: wall
    // and dummy particles carry the wall velocity.
    divergence_.assign(n, 0.0);
    for_each_row(n, nl, [&](std::size_t i, auto periodic) {
      if (row_of_[i] == kNoRow) return;
      double s = 0.0;
      for_each_pair<decltype(periodic)::value>(
          ps, nl, i, c.r_nd, [&](std::uint32_t j, double dx, double dy, double dz, double r2, double w) {
            s += ((ps.vx[j] - ps.vx[i]) * dx + (ps.vy[j] - ps.vy[i]) * dy + (ps.vz[j] - ps.vz[i]) * dz) / r2 *
                 w;
          });
      divergence_[i] = c.grad_coef * s;
    });
  }

  // Row i of -rho_ref <div(grad p / rho)> = b: A_ii = k sum_j s_ij w_ij
  // (+ alpha rho_ref/dt^2), A_ij = -k s_ij w_ij for unknown j, with
  // s_ij = rho_ref/rho_ij and the pair density rho_ij = (rho_i + rho_j)/2
  // (1 for a single density, where this is the plain Laplacian scaled by
  // rho); surface particles (p = 0) drop out of the columns, dummy
  // particles carry no pressure and take no part. Symmetric (s_ij is), and
  // positive definite as long as every connected group touches the surface
  // or has compressibility.
  // Each row is sized by its list entries that have a row, whatever their
  // distance: an upper bound that costs no distance (a pass computing them
  // was a third of the assembly). The rows are the list's at the positions
  // of this solve, so the bound is almost always exact; shrink_rows() closes
  // the gaps it leaves otherwise.
  matrix_.begin_assembly(rows, rows);
  for_each_row(rows, nl, [&](std::size_t r, auto) {
    std::size_t count = 1;
    for (const std::uint32_t j : nl.neighbors_within(particle_of_[r], c.r_lap)) count += row_of_[j] != kNoRow;
    matrix_.set_row_size(r, count);
  });
  matrix_.finish_sizes();
  row_used_.resize(rows);
  rhs_.resize(rows);
  sol_.resize(rows);
  const double gamma = settings.mixed_weight;
  const double rho = props.reference_density;
  const bool uniform = props.uniform_density;
  for_each_row(rows, nl, [&](std::size_t r, auto periodic) {
    const std::size_t i = particle_of_[r];
    auto cols = matrix_.row_cols_mut(r);
    auto vals = matrix_.row_vals_mut(r);
    double diag = settings.compressibility * rho / (dt * dt);
    linear::CsrMatrix::RowWriter row(cols, vals, static_cast<linear::Index>(r));
    for_each_pair<decltype(periodic)::value>(
        ps, nl, i, c.r_lap, [&](std::uint32_t j, double, double, double, double, double w) {
          if (!has_pressure(ps.role[j])) return;
          const double a =
              uniform ? c.lap_coef * w : c.lap_coef * w * (2.0 * rho / (props.density[i] + props.density[j]));
          diag += a;
          if (row_of_[j] != kNoRow) row.add(row_of_[j], -a);
        });
    const std::size_t k = row.finish(diag);
    row_used_[r] = static_cast<linear::Offset>(k);
    // Preconditioners need ascending columns; sorted here, while the row is
    // in cache (a sort_rows() pass afterwards was 2.6 % of a 2-D step).
    linear::CsrMatrix::sort_row(cols.first(k), vals.first(k));
    // The density error at x* holds the compression of this step's own
    // move, about -dt n0 div u*, and the disorder carried in from earlier
    // steps. The density term's stiffness rho/dts^2 is that of the step
    // dts (>= dt), so a step forced short corrects the disorder at the
    // same rate in time instead of the same share per step, and the same
    // disorder does not kick harder the shorter the step. The density
    // source, split this way, still removes the share `relaxation` of
    // the divergence in every step: the divergence that its density term
    // holds, -dt/dts^2 of it, is topped up to -1/dt. dts = dt gives the
    // classic sources.
    const double density_term = rho / (dts * dts) * (ps.number_density[i] - c.n0_nd) / c.n0_nd;
    if (mixed)
      rhs_[r] = -rho / dt * divergence_[i] + gamma * density_term;
    else if (split_density)
      rhs_[r] = settings.relaxation * (density_term - rho * (1.0 / dt - dt / (dts * dts)) * divergence_[i]);
    else
      rhs_[r] = settings.relaxation * density_term;
    sol_[r] = ps.pressure[i];  // warm start from the last step's pressure
  });
  matrix_.shrink_rows(row_used_);
  t_assembly_ = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  // Row r continues the row its particle had in the last solve (if it had
  // one): the particles were re-sorted and the free surface moved, but most
  // rows carry on, and so can the preconditioner.
  old_of_new_.resize(rows);
  parallel_for(rows, [&](std::size_t r) {
    const std::uint32_t id = ps.id[particle_of_[r]];
    old_of_new_[r] = id < row_of_id_.size() ? row_of_id_[id] : linear::kNewRow;
  });
  // Warm start: rows that carry on start from the last solve's own solution
  // rather than from ps.pressure, which the clamp set to zero where the
  // solution was negative (8.88 CG iterations a step against 9.17 on the
  // 2-D dam break). Only while the hierarchy carries over: a fresh set-up
  // is where a checkpoint may be written (Simulation::at_resumable_step),
  // so such a step must depend on the particles alone, as it does when
  // starting from ps.pressure.
  if (!last_solution_.empty() && !solver_.next_solve_is_fresh(solve_settings)) {
    parallel_for(rows, [&](std::size_t r) {
      const linear::Index old = old_of_new_[r];
      if (old != linear::kNewRow) sol_[r] = last_solution_[old];
    });
  }
  const SolveStats stats = solver_.solve_remapped(matrix_, rhs_, sol_, solve_settings, old_of_new_);
  // The rows of this solve by particle id, for the next one (ids are
  // unique, so the passes write disjoint entries).
  parallel_for(last_ids_.size(), [&](std::size_t k) { row_of_id_[last_ids_[k]] = linear::kNewRow; });
  last_ids_.resize(rows);
  parallel_for(rows, [&](std::size_t r) { last_ids_[r] = ps.id[particle_of_[r]]; });
  const std::size_t id_end = 1 + static_cast<std::size_t>(parallel_max(
                                     rows, [&](std::size_t r) { return static_cast<double>(last_ids_[r]); }));
  if (id_end > row_of_id_.size()) row_of_id_.resize(id_end, linear::kNewRow);
  parallel_for(rows, [&](std::size_t r) { row_of_id_[last_ids_[r]] = static_cast<linear::Index>(r); });
  t_solve_ = seconds_since(t1);
  const bool clamp = settings.clamp_negative;
  parallel_for(rows, [&](std::size_t r) {
    const double p = sol_[r];
    ps.pressure[particle_of_[r]] = (clamp && p < 0.0) ? 0.0 : p;
  });
  // sol_ is written afresh by the next assembly.
  std::swap(last_solution_, sol_);
  return stats;
}

double PressureStep::correct(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props,
                             const MpsConstants& c, const PressureSettings& settings, double dt) {
  const std::size_t n = ps.size();
  pressure_gradient(ps, nl, c, settings.gradient, settings.correction_threshold,
                    props.uniform_density ? std::span<const double>{} : props.density, dux_, duy_, duz_);
  const bool three_d = c.dimension == 3;
  double moved2 = 0.0;
  const auto m = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) reduction(max : moved2) if (n > kParallelMinItems)
  for (std::int64_t k = 0; k < m; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (ps.role[i] != ParticleRole::Fluid) continue;
    const double s = -dt / props.density[i];
    const double mx = dt * s * dux_[i], my = dt * s * duy_[i], mz = three_d ? dt * s * duz_[i] : 0.0;
    ps.vx[i] += s * dux_[i];
    ps.vy[i] += s * duy_[i];
    ps.x[i] += mx;
    ps.y[i] += my;
    if (three_d) {
      ps.vz[i] += s * duz_[i];
      ps.z[i] += mz;
    }
    moved2 = std::max(moved2, mx * mx + my * my + mz * mz);
  }
  return std::sqrt(moved2);
}

}  // namespace mpsoil
