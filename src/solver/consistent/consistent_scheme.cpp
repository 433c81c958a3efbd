#include "solver/consistent/consistent_scheme.hpp"

#include <fmt/format.h>

#include <chrono>
#include <limits>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "mps/operators.hpp"
#include "solver/consistent/wall_guard.hpp"

namespace mpsoil {

namespace {

// The largest shift a step, in l0 (the classic scheme's default).
constexpr double kMaxShift = 0.05;

// The consistent scheme frees the tangential velocity of a free-slip
// wall's particles, which needs one normal per body: a flat plate. Per
// body, the plate's normal axis, or -1 (no free-slip wall).
std::vector<int> free_slip_axes(std::span<const BodySpec> bodies, int dimension) {
  std::vector<int> axes(bodies.size(), -1);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const BodySpec& body = bodies[b];
    if (body.role == BodyRole::Fluid || !body.free_slip) continue;
    int axis = -1;
    if (body.wall_form == WallForm::Solid && body.shape == ShapeKind::Box) {
      axis = 0;
      for (int a = 1; a < dimension; ++a)
        if (body.max[a] - body.min[a] < body.max[axis] - body.min[axis]) axis = a;
    } else if (body.wall_form == WallForm::Solid && body.shape == ShapeKind::Cylinder &&
               body.height <= 2.0 * body.radius) {
      axis = body.axis;
    }
    if (axis < 0)
      throw InputError(body.where,
                       fmt::format("body '{}': slip = \"free_slip\" with [solver] scheme = \"consistent\" "
                                   "is supported for flat plates only (a solid box, or a cylinder no "
                                   "longer than its diameter); use no_slip or scheme = \"classic\"",
                                   body.name));
    axes[b] = axis;
  }
  return axes;
}
}  // namespace

ConsistentScheme::ConsistentScheme(const SchemeSetup& setup)
    : settings_(read_consistent_settings(params::section(*setup.sections, "consistent"))),
      continue_on_failure_(continue_on_failure(*setup.sections)),
      consts_(setup.constants),
      gravity_(setup.gravity),
      dimension_(setup.dimension),
      wall_distance_(setup.bodies, setup.dimension, setup.constants.spacing, setup.constants.r_max,
                     setup.domain),
      free_slip_axis_(free_slip_axes(setup.bodies, setup.dimension)),
      forces_(setup.bodies.size(), BodyForce{}),
      stress_memory_(setup.materials),
      surface_settings_(read_free_surface_settings(params::section(*setup.sections, "pressure"))) {
  for (const auto& m : setup.materials) shear_dependent_ = shear_dependent_ || m.instance->shear_dependent();
}

std::unique_ptr<SolverScheme> ConsistentScheme::create(const SchemeSetup& setup) {
  return std::make_unique<ConsistentScheme>(setup);
}

double ConsistentScheme::stability_limit(const SimulationState&, double) const {
  return std::numeric_limits<double>::infinity();
}

double ConsistentScheme::limit_step(double dt, const ParticleProperties&) const { return dt; }

std::vector<std::uint8_t> ConsistentScheme::fixed_components(const ParticleSet& ps) const {
  const std::uint8_t planar = dimension_ == 2 ? 4 : 0;  // z is not a degree of freedom in 2-D
  std::vector<std::uint8_t> fixed(ps.size(), StokesStep::kAllFixed);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] == ParticleRole::Fluid) {
      // A particle in an inlet's buffer moves at the inlet's velocity: a
      // given velocity, as on a moving wall; its row carries no constraint
      // (StokesStep::mark_given_rows).
      fixed[i] = ps.inlet_buffer[i] != 0 ? StokesStep::kAllFixed : planar;
    } else {
      const int axis = free_slip_axis_[ps.body[i]];
      if (axis >= 0) fixed[i] = static_cast<std::uint8_t>(planar | (1u << axis));
    }
  }
  return fixed;
}

StokesResult ConsistentScheme::solve(StepContext& ctx, double dt) {
  SimulationState& state = ctx.step_state();
  ctx.hold_inlet_velocities();
  return stokes_.solve(state.particles, ctx.neighbor_list(), ctx.particle_properties(), consts_, gravity_, dt,
                       settings_, fixed_components(state.particles), wall_distance_, state.body_displacement,
                       surface_, solid_);
}

void ConsistentScheme::step(StepContext& ctx, double dt, double) {
  ParticleSet& ps = ctx.step_state().particles;
  StepReport& report = ctx.report();
  // No density term to stiffen: the divergence is solved for.
  report.density_dt = 0.0;
  solid_ = stress_memory_.prepare(ps, ctx.particle_properties(), dt);
  prepare_inertial_step(ctx, dt);
  ctx.apply_surface_tension(dt);
  const auto t0 = Clock::now();
  StokesResult res = solve(ctx, dt);
  if (ctx.step_state().step == 0 && shear_dependent_) {
    // The first step has no previous shear rate to lag: every Bingham
    // particle would start rigid, and a soil that should flow would carry
    // its rigid-state stress for one step (a false peak at the first strain
    // increment). One more solve with the rates of the first gives the step
    // the state of its own flow. Later steps lag by one step, as tested.
    ctx.refresh_properties();
    solid_ = stress_memory_.prepare(ps, ctx.particle_properties(), dt);
    const auto u0x = ctx.start_velocity(0), u0y = ctx.start_velocity(1), u0z = ctx.start_velocity(2);
    ps.vx.assign(u0x.begin(), u0x.end());
    ps.vy.assign(u0y.begin(), u0y.end());
    ps.vz.assign(u0z.begin(), u0z.end());
    ctx.apply_surface_tension(dt, false);
    res = solve(ctx, dt);
  }
  report.t_viscosity = seconds_since(t0);
  report.implicit_viscosity = true;
  report.viscosity = res.velocity;
  report.pressure = res.pressure;
  check_converged(res, ctx.step_state());
  stress_memory_.advance(ps, stokes_, dt);
  store_reactions(ps);  // now, while the particle order matches the solve
  ctx.move_particles(dt);
  report.collisions = guard_walls(ps, ctx.neighbor_list(), wall_distance_, ctx.step_state().body_displacement,
                                  consts_.spacing, dimension_);
}

void ConsistentScheme::prepare_inertial_step(StepContext& ctx, double dt) {
  surface_.clear();
  ParticleSet& ps = ctx.step_state().particles;
  const ParticleProperties& props = ctx.particle_properties();
  if (!settings_.inertial_pressure) return;
  bool any = false;
  for (std::size_t i = 0; i < ps.size() && !any; ++i)
    any = ps.role[i] == ParticleRole::Fluid &&
          inertia_matters(props.density[i], props.viscosity[i], consts_.spacing, dt);
  if (!any || (settings_.density_relaxation == 0.0 && settings_.shifting == 0.0)) return;
  const NeighborList& nl = ctx.neighbor_list();
  number_density(ps, nl, consts_.r_nd, ps.number_density);
  detect_free_surface(ps, nl, consts_, surface_settings_, surface_);
  if (settings_.shifting == 0.0) return;
  // A particle whose inertia is negligible (a soil at rest under water)
  // holds its place, and its neighbours shift only along it, as along a
  // free surface.
  held_ = surface_;
  // Nor does a solid: its stress belongs to its material points, and a
  // shift would move the stress off them.
  // Nor does a particle in an inlet's buffer: its motion is prescribed.
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.role[i] == ParticleRole::Fluid &&
        (!inertia_matters(props.density[i], props.viscosity[i], consts_.spacing, dt) ||
         stress_memory_.carries_stress(ps, i) || ps.inlet_buffer[i] != 0))
      held_[i] = 1;
  const ShiftingSettings shift{
      .enabled = true, .coefficient = settings_.shifting, .max_shift = kMaxShift * consts_.spacing};
  shifting_.apply(ps, nl, consts_, shift, held_);
}

void ConsistentScheme::check_converged(const StokesResult& res, const SimulationState& state) const {
  if ((res.velocity.converged && res.pressure.converged) || continue_on_failure_) return;
  const ConsistentSettings& s = settings_;
  throw NumericalFault(fmt::format(
      "step {}, t = {:.6g} s: the coupled velocity-pressure solve did not converge (velocity: relative "
      "residual {:.3g} after {} CG iterations, tolerance {:.3g}; divergence {:.3g} after {} pressure "
      "updates, tolerance {:.3g}). {}",
      state.step, state.time, res.velocity.relative_residual, res.velocity.iterations, s.tolerance,
      res.pressure.relative_residual, res.pressure.iterations, s.divergence_tolerance,
      !res.velocity.converged
          ? fmt::format("Raise consistent.max_iterations (now {}) or loosen consistent.tolerance; {}",
                        s.max_iterations, kGoOnHint)
          : fmt::format("Raise consistent.max_pressure_iterations (now {}) or consistent.penalty (now {:g}: "
                        "fewer pressure updates, each velocity solve harder); a fluid that starts from rest "
                        "needs the most, as its divergence is measured against a shear rate near zero; {}",
                        s.max_pressure_iterations, s.penalty, kGoOnHint)));
}

void ConsistentScheme::store_reactions(const ParticleSet& ps) {
  forces_.assign(forces_.size(), BodyForce{});
  const auto& fp = stokes_.reaction_pressure();
  const auto& fv = stokes_.reaction_viscous();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] == ParticleRole::Fluid) continue;
    BodyForce& f = forces_[ps.body[i]];
    f.pressure = f.pressure + fp[i];
    f.viscous = f.viscous + fv[i];
  }
}

std::vector<BodyForce> ConsistentScheme::body_forces(const SimulationState&, const NeighborList&,
                                                     const ParticleProperties&) const {
  return forces_;
}

}  // namespace mpsoil
