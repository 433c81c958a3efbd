#include "solver/classic/classic_scheme.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "solver/classic/wall_forces.hpp"
#include "solver/classic/wall_patches.hpp"
#include "solver/classic/wall_surface.hpp"

namespace mpsoil {

namespace {

LinearSolveSettings solve_settings(double tol, int maxit, const std::string& preconditioner,
                                   std::size_t amg_min_rows = LinearSolveSettings{}.amg_min_rows) {
  LinearSolveSettings s;
  s.tolerance = tol;
  s.max_iterations = maxit;
  s.amg_min_rows = amg_min_rows;
  if (preconditioner != "auto") s.preconditioner = linear::parse_preconditioner(preconditioner);
  return s;
}

// What a person can change when the linear solve of `table` ("pressure" or
// "viscosity") fails: the keys, with the limit in force.
std::string unconverged_hint(const char* table, int max_iterations) {
  return fmt::format(
      "Raise {0}.max_iterations (now {1}) or loosen {0}.tolerance, or choose {0}.preconditioner; {2}", table,
      max_iterations, kGoOnHint);
}
}  // namespace

LinearSolveSettings pressure_solve_settings(const PressureSettings& p, int dimension) {
  LinearSolveSettings s =
      solve_settings(p.tolerance, p.max_iterations, p.preconditioner, kPressureAmgMinRows);
  s.max_setup_reuse = p.preconditioner_reuse;
  if (dimension == 2) s.amg.strength_threshold = kPressureAmgStrength2d;
  return s;
}

ClassicScheme::ClassicScheme(const SchemeSetup& setup)
    : settings_(read_classic_settings(*setup.sections, setup.constants.spacing)),
      consts_(setup.constants),
      gravity_(setup.gravity),
      dimension_(setup.dimension),
      body_count_(setup.bodies.size()) {
  for (const auto& m : setup.materials) shear_dependent_ = shear_dependent_ || m.instance->shear_dependent();
  // What is fixed to a wall particle (its patch of the wall surface, its
  // depth below it) comes from the set-up particles, by id.
  const ParticleSet& initial = *setup.initial_particles;
  wall_patches_ = wall_patches(setup.bodies, setup.dimension, consts_.spacing, initial);
  if (settings_.viscosity.wall == NoSlipWall::Mirror)
    viscosity_.set_no_slip_surface(
        wall_surface_points(setup.bodies, setup.dimension, consts_.spacing, setup.domain, initial));
}

std::unique_ptr<SolverScheme> ClassicScheme::create(const SchemeSetup& setup) {
  return std::make_unique<ClassicScheme>(setup);
}

double ClassicScheme::stability_limit(const SimulationState& state, double courant) const {
  // The acceleration limit guards the explicit parts of the step.
  if (state.last_max_accel > 0) return courant * std::sqrt(consts_.spacing / state.last_max_accel);
  return std::numeric_limits<double>::infinity();
}

bool ClassicScheme::use_implicit_viscosity(double dt_other, const ParticleProperties& props) const {
  switch (settings_.viscosity.method) {
    case ViscosityMethod::Explicit:
      return false;
    case ViscosityMethod::Implicit:
      return true;
    case ViscosityMethod::Auto:
      return explicit_viscosity_limit(consts_, props.min_density, props.max_viscosity) < dt_other;
  }
  return true;
}

double ClassicScheme::limit_step(double dt, const ParticleProperties& props) const {
  if (use_implicit_viscosity(dt, props)) return dt;
  return std::min(dt, explicit_viscosity_limit(consts_, props.min_density, props.max_viscosity));
}

double ClassicScheme::density_step(double dt, double stability_limit, const SimulationState& state,
                                   const ParticleProperties& props) const {
  const PressureSettings& p = settings_.pressure;
  if (p.density_step_factor == 0.0 || p.density_step_ratio == 1.0) return dt;  // the classic form
  // A fluid at rest has no Courant limit to speak of, but its pressure
  // still carries its weight, and the density error that does so grows
  // with dt_s^2: the cap is the time in which the pressure's largest
  // acceleration moves a particle factor^2 / 2 of a spacing.
  const double a = state.last_pressure_accel;
  double dts = stability_limit;
  if (a > 0) dts = std::min(dts, p.density_step_factor * std::sqrt(consts_.spacing / a));
  // Viscosity damps a velocity over a spacing within the explicit limit
  // rho l0^2 / (2 d eta) (of the least viscous particle): past it the kicks
  // the density term gives die out anyway, and a longer dt_s would only let
  // the density error pile up (a quasi-static UCT would compact).
  dts = std::min(dts, explicit_viscosity_limit(consts_, props.reference_density, props.min_viscosity));
  // Where nothing binds (no motion and no pressure) the step is all there
  // is to go by; and never more than the ratio's steps: the density error
  // piles up over the steps of one dt_s.
  return std::isfinite(dts) ? std::clamp(dts, dt, std::max(dt, p.density_step_ratio * dt)) : dt;
}

void ClassicScheme::step(StepContext& ctx, double dt, double stability_limit) {
  StepReport& report = ctx.report();
  report.density_dt = density_step(dt, stability_limit, ctx.step_state(), ctx.particle_properties());
  predict(ctx, dt);
  project(ctx, dt);
  shift(ctx, dt);
}

// 1. Predictor: surface tension, gravity and viscosity on the positions
// x^n; 2. move to x* = x^n + dt u* (walls follow their prescribed motion,
// the particles held at an inlet move at its velocity).
void ClassicScheme::predict(StepContext& ctx, double dt) {
  ParticleSet& ps = ctx.step_state().particles;
  StepReport& report = ctx.report();
  const ViscositySettings& v = settings_.viscosity;
  ctx.apply_surface_tension(dt);
  const auto t0 = Clock::now();
  report.implicit_viscosity = use_implicit_viscosity(dt * 1.000001, ctx.particle_properties());
  report.viscosity = viscosity_.apply(ps, ctx.neighbor_list(), ctx.particle_properties(), consts_, gravity_,
                                      dt, report.implicit_viscosity,
                                      solve_settings(v.tolerance, v.max_iterations, v.preconditioner));
  report.t_viscosity = seconds_since(t0);
  if (!report.viscosity.converged && !settings_.pressure.continue_on_failure)
    throw NumericalFault(fmt::format(
        "step {}, t = {:.6g} s: the implicit viscosity solve did not converge "
        "(relative residual {:.3g} after {} iterations, tolerance {:.3g}). {}",
        ctx.step_state().step, ctx.step_state().time, report.viscosity.relative_residual,
        report.viscosity.iterations, v.tolerance, unconverged_hint("viscosity", v.max_iterations)));
  ctx.move_particles(dt);
}

// 3. Pressure on x*: the neighbour list is rebuilt without sorting, so
// particle indices (and the saved u^n) stay valid within the step.
void ClassicScheme::project(StepContext& ctx, double dt) {
  ParticleSet& ps = ctx.step_state().particles;
  StepReport& report = ctx.report();
  const PressureSettings& p = settings_.pressure;
  const auto t0 = Clock::now();
  ctx.rebuild_neighbors_in_place();
  report.t_neighbors += seconds_since(t0);
  report.pressure = pressure_.solve(ps, ctx.neighbor_list(), ctx.particle_properties(), consts_, p, dt,
                                    report.density_dt, pressure_solve_settings(p, dimension_));
  report.t_pressure_assembly = pressure_.assembly_seconds();
  report.t_pressure_solve = pressure_.solve_seconds();
  report.surface_particles = pressure_.surface_count();
  if (!report.pressure.converged && !p.continue_on_failure)
    throw NumericalFault(
        fmt::format("step {}, t = {:.6g} s: the pressure solve did not converge "
                    "(relative residual {:.3g} after {} iterations, tolerance {:.3g}). {}",
                    ctx.step_state().step, ctx.step_state().time, report.pressure.relative_residual,
                    report.pressure.iterations, p.tolerance, unconverged_hint("pressure", p.max_iterations)));
}

// 4. Correction, then the collision term and particle shifting.
void ClassicScheme::shift(StepContext& ctx, double dt) {
  ParticleSet& ps = ctx.step_state().particles;
  NeighborList& nl = ctx.neighbor_list();
  StepReport& report = ctx.report();
  const auto t0 = Clock::now();
  const double moved = pressure_.correct(ps, nl, ctx.particle_properties(), consts_, settings_.pressure, dt);
  ctx.step_state().last_pressure_accel = moved / (dt * dt);  // |dt^2 grad p / rho|, the largest
  // The correction moved the particles: the near rows no longer hold every
  // pair within r_nd, the full rows still do; the near rows still hold every
  // pair within r_nd - 2 moved, which the collision term's 0.5 l0 is well
  // inside (it reads ~13 entries a row in 2-D instead of ~30).
  nl.shrink_near(moved);
  if (settings_.collision.enabled)
    report.collisions = collision_.apply(ps, nl, ctx.particle_properties(), consts_, settings_.collision, dt);
  nl.drop_near();  // the collision term moved them again
  if (settings_.shifting.enabled) {
    // Shifting reaches r_nd only: the near rows filtered anew at the moved
    // positions give it the same pairs in the same order as the full rows
    // (bit for bit), without its filter's unpredictable branch. 2-D only:
    // in 3-D (~119 entries a row, ~37 within r_nd) the refilter costs more
    // than it saves, and the pair loop's packed blocks hand shifting only
    // the pairs within r_nd anyway. Only the rows shifting reads (fluid,
    // off the surface): a third fewer (phase times: scripts/bench-phases.sh).
    if (consts_.r_nd < consts_.r_max && dimension_ == 2) {
      ParticleShifting::moving_rows(ps, pressure_.surface(), shifted_rows_);
      nl.refilter_near(ps, consts_.r_nd, shifted_rows_);
    }
    shifting_.apply(ps, nl, consts_, settings_.shifting, pressure_.surface());
    nl.drop_near();
  }
  ctx.wrap_periodic();
  // Counted with the rest of the step (it was in no phase, so the phases
  // summed to 80 % of a 2-D dam-break step).
  report.t_other = seconds_since(t0);
}

void ClassicScheme::after_neighbor_rebuild(StepContext& ctx) {
  if (!shear_dependent_) return;
  ParticleSet& ps = ctx.step_state().particles;
  shear_stencil_.build(ps, ctx.neighbor_list(), consts_.r_nd);
  std::vector<double> rates;
  shear_rates(ps, shear_stencil_, rates);
  ps.shear_rate = std::move(rates);
  ctx.refresh_properties();
}

std::vector<BodyForce> ClassicScheme::body_forces(const SimulationState& state, const NeighborList& nl,
                                                  const ParticleProperties& props) const {
  return measure_body_forces(state.particles, nl, props, consts_, wall_patches_, body_count_,
                             viscosity_.no_slip_surface());
}

bool ClassicScheme::at_resumable_step() const {
  // The pressure solve may carry its AMG hierarchy over steps, and a
  // checkpoint does not hold one.
  return pressure_.next_solve_is_fresh(pressure_solve_settings(settings_.pressure, dimension_));
}

std::string ClassicScheme::wait_note() const {
  return fmt::format(
      "going on for up to {} steps, to the next fresh set-up of the pressure solve's AMG hierarchy",
      settings_.pressure.preconditioner_reuse);
}

}  // namespace mpsoil
