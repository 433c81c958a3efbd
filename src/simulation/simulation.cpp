#include "simulation/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "core/parallel.hpp"
#include "measure/wall_patches.hpp"
#include "mps/operators.hpp"
#include "output/vtu_writer.hpp"
#include "simulation/body_motion.hpp"
#include "simulation/stop_request.hpp"
#include "solver/free_surface.hpp"
#include "state/checkpoint_store.hpp"

namespace mpsoil {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

LinearSolveSettings solve_settings(double tol, int maxit, const std::string& preconditioner,
                                   std::size_t amg_min_rows = LinearSolveSettings{}.amg_min_rows) {
  LinearSolveSettings s;
  s.tolerance = tol;
  s.max_iterations = maxit;
  s.amg_min_rows = amg_min_rows;
  if (preconditioner != "auto") s.preconditioner = linear::parse_preconditioner(preconditioner);
  return s;
}

// The end of every unconverged-solve message: how to go on instead.
constexpr const char* kGoOnHint = "pressure.on_failure = \"continue\" lets a run go on past such a step";

// What a person can change when a linear solve of `table` ("pressure",
// "viscosity" or "solver") fails: the keys, with the limit in force.
std::string unconverged_hint(const char* table, int max_iterations) {
  return fmt::format(
      "Raise {0}.max_iterations (now {1}) or loosen {0}.tolerance{2}; {3}", table, max_iterations,
      std::string_view(table) == "solver" ? "" : fmt::format(", or choose {}.preconditioner", table),
      kGoOnHint);
}
}  // namespace

Simulation::Simulation(const Scenario& scenario, SimulationOptions options)
    : sc_(scenario),
      opt_(std::move(options)),
      setup_(build_particles(scenario)),
      state_(scenario.dimension),
      inflow_(scenario) {
  consts_ = make_mps_constants(sc_);
  domain_.lo = sc_.domain.min;
  domain_.hi = sc_.domain.max;
  domain_.periodic = sc_.domain.periodic;
  // What is derived from the set-up (wall patches and surfaces, by particle
  // id) comes from the set-up particles, fresh or resumed alike.
  wall_patches_ = wall_patches(sc_, setup_.particles);
  if (sc_.viscosity.wall == NoSlipWall::Mirror)
    viscosity_.set_no_slip_surface(wall_surface_points(sc_, setup_.particles));
  if (opt_.resume_from) {
    const SimulationState& from = *opt_.resume_from;
    // Inlets and outlets change the fluid count; walls are never made or removed.
    const bool flow = !inflow_.empty();
    const auto fixed = [](const ParticleSet& p) { return p.size() - p.count(ParticleRole::Fluid); };
    if (from.particles.dimension() != sc_.dimension || fixed(from.particles) != fixed(setup_.particles) ||
        (!flow && from.particles.size() != setup_.particles.size()) ||
        from.body_displacement.size() != sc_.bodies.size() || from.inlets.size() != sc_.inlets.size() ||
        from.outlets.size() != sc_.outlets.size())
      throw InputError(fmt::format(
          "--resume: the checkpoint holds {} particles ({} wall and dummy) in {}-D, {} bodies, "
          "{} inlets and {} outlets; the scenario makes {} ({} wall and dummy) in {}-D, {} "
          "bodies, {} inlets and {} outlets",
          from.particles.size(), fixed(from.particles), from.particles.dimension(),
          from.body_displacement.size(), from.inlets.size(), from.outlets.size(), setup_.particles.size(),
          fixed(setup_.particles), sc_.dimension, sc_.bodies.size(), sc_.inlets.size(), sc_.outlets.size()));
    state_ = from;
    resumed_ = true;
  } else {
    state_.particles = setup_.particles;
    state_.body_displacement.assign(sc_.bodies.size(), Vec3{0, 0, 0});
    // Wall particles carry their body's velocity from the start.
    set_wall_velocities(sc_, state_.particles, 0.0);
    state_.last_max_accel = norm(sc_.gravity);
    state_.last_pressure_accel = norm(sc_.gravity);  // what the pressure will carry at rest
    state_.next_frame_time = 0.0;
    inflow_.start(state_, setup_.particles.size());
  }
  ParticleSet& ps = state_.particles;
  for (const auto& m : sc_.materials) shear_dependent_ = shear_dependent_ || m.instance->shear_dependent();
  if (sc_.surface_tension.enabled) {
    for (const auto& m : sc_.materials) sigma_.push_back(m.surface_tension);
    if (std::all_of(sigma_.begin(), sigma_.end(), [](double s) { return s <= 0.0; })) sigma_.clear();
  }
  free_slip_axis_.assign(sc_.bodies.size(), -1);
  consistent_forces_.assign(sc_.bodies.size(), BodyForce{});  // no force before the first step
  if (sc_.scheme == Scheme::Consistent) {
    wall_distance_.emplace(sc_);
    for (std::size_t b = 0; b < sc_.bodies.size(); ++b) {
      const BodySpec& body = sc_.bodies[b];
      if (body.role == BodyRole::Fluid || !body.free_slip) continue;
      // The consistent scheme frees the tangential velocity of a free-slip
      // wall's particles, which needs one normal per body: a flat plate.
      int axis = -1;
      if (body.wall_form == WallForm::Solid && body.shape == ShapeKind::Box) {
        axis = 0;
        for (int a = 1; a < sc_.dimension; ++a)
          if (body.max[a] - body.min[a] < body.max[axis] - body.min[axis]) axis = a;
      } else if (body.wall_form == WallForm::Solid && body.shape == ShapeKind::Cylinder &&
                 body.height <= 2.0 * body.radius) {
        axis = body.axis;
      }
      if (axis < 0)
        throw InputError(body.where, fmt::format("body '{}': slip = \"free_slip\" with [solver] scheme = \"consistent\" "
                                                 "is supported for flat plates only (a solid box, or a cylinder no "
                                                 "longer than its diameter); use no_slip or scheme = \"classic\"",
                                                 body.name));
      free_slip_axis_[b] = axis;
    }
  }
  // A resumed state is already wrapped and sorted by cell (each step ends
  // so, and the sort is stable), so this gives the neighbours and number
  // densities the interrupted run had.
  wrap_periodic();
  rebuild_neighbors(true);
  number_density(ps, nl_, consts_.r_nd, ps.number_density);
}

void Simulation::rebuild_neighbors(bool sort) {
  // 3-D: cells of half the radius (reach 2), ~470 candidates a particle
  // instead of ~800 at 3.1 l0; the 3-D dam break's neighbour phase fell by
  // 17-19 %. In 2-D (~60 instead of ~86, in shorter runs) the list build
  // got no faster, 0.66 -> 0.73 s at 2 threads (docs/PERFORMANCE.md).
  grid_.build(state_.particles, consts_.r_max, &domain_, sort, sc_.dimension == 3 ? 2 : 1);
  // Most passes of a step reach r_nd only (number density, gradient,
  // surface detection), about two thirds of the list's radius. The near
  // rows cost one more compare and compressed store per four candidates of
  // the scan, less than they save in 2-D (2-D dam break 3.36 -> 3.27 s) and,
  // since the scan went four candidates at a time, in 3-D too (~37 of ~119
  // entries a row: 3-D dam break neighbour phase 1.18 -> 0.95 s; before, at
  // two compares and stores per candidate, 11.5 -> 12.0 s in all;
  // docs/PERFORMANCE.md).
  nl_.build(state_.particles, grid_, consts_.r_max, keeps_near_rows() ? consts_.r_nd : 0.0);
  if (sort) {
    refresh_properties();
  } else {
    // Unsorted (the classic step's list at x*): the particles kept their
    // order, materials and shear rates since the last sorted build, so
    // only the wall densities, which depend on the neighbours, are redone
    // (the properties' pass was 0.4 % of a 2-D dam-break step).
    set_wall_densities(state_.particles, nl_, consts_.r_lap, props_);
  }
}

bool Simulation::keeps_near_rows() const { return consts_.r_nd < consts_.r_max; }

void Simulation::refresh_properties() {
  update_properties(sc_, state_.particles, state_.particles.shear_rate, props_);
  set_wall_densities(state_.particles, nl_, consts_.r_lap, props_);
}

FlowState Simulation::flow_state(std::size_t i) const {
  const ParticleSet& ps = state_.particles;
  if (ps.role[i] != ParticleRole::Fluid) return FlowState::Newtonian;
  return sc_.materials[ps.material[i]].instance->state(ps.shear_rate[i]);
}

void Simulation::update_shear_rates() {
  if (!shear_dependent_) return;
  shear_stencil_.build(state_.particles, nl_, consts_.r_nd);
  std::vector<double> rates;
  shear_rates(state_.particles, shear_stencil_, rates);
  state_.particles.shear_rate = std::move(rates);
  refresh_properties();
}

std::vector<std::uint8_t> Simulation::fixed_components() const {
  const ParticleSet& ps = state_.particles;
  const std::uint8_t planar = sc_.dimension == 2 ? 4 : 0;  // z is not a degree of freedom in 2-D
  std::vector<std::uint8_t> fixed(ps.size(), StokesStep::kAllFixed);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] == ParticleRole::Fluid) {
      fixed[i] = planar;
    } else {
      const int axis = free_slip_axis_[ps.body[i]];
      if (axis >= 0) fixed[i] = static_cast<std::uint8_t>(planar | (1u << axis));
    }
  }
  return fixed;
}

void Simulation::wrap_periodic() {
  ParticleSet& ps = state_.particles;
  std::vector<double>* coord[3] = {&ps.x, &ps.y, &ps.z};
  for (int a = 0; a < sc_.dimension; ++a) {
    if (!domain_.periodic[a]) continue;
    const double lo = domain_.lo[a], period = domain_.period(a);
    for (double& x : *coord[a]) x = wrap_coordinate(x, lo, period);
  }
}

bool Simulation::use_implicit_viscosity(double dt_other) const {
  switch (sc_.viscosity.method) {
    case ViscosityMethod::Explicit: return false;
    case ViscosityMethod::Implicit: return true;
    case ViscosityMethod::Auto:
      return explicit_viscosity_limit(consts_, props_.min_density, props_.max_viscosity) < dt_other;
  }
  return true;
}

Simulation::StepChoice Simulation::choose_dt() const {
  const auto& ts = sc_.time_step;
  const ParticleSet& ps = state_.particles;
  const double u_max = std::sqrt(parallel_max(
      ps.size(), [&](std::size_t i) { return ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i] + ps.vz[i] * ps.vz[i]; }));
  double limit = std::numeric_limits<double>::infinity();
  if (u_max > 0) limit = ts.courant * consts_.spacing / u_max;
  // The acceleration limit guards the explicit parts of the classic step;
  // the consistent step is implicit in velocity and pressure.
  if (state_.last_max_accel > 0 && sc_.scheme == Scheme::Classic)
    limit = std::min(limit, ts.courant * std::sqrt(consts_.spacing / state_.last_max_accel));
  // The first step: dt_initial as given, unless it would overrun the first
  // frame or the end time (then it lands on them like any other step).
  const double to_end = sc_.end_time - state_.time;
  const double to_frame = state_.next_frame_time - state_.time;
  const double target = (to_frame > 0 && to_frame < to_end) ? to_frame : to_end;
  if (state_.step == 0 && ts.dt_initial > 0 && !(target > 0 && ts.dt_initial > target))
    return {ts.dt_initial, limit};
  double dt = state_.step == 0 && ts.dt_initial > 0 ? ts.dt_initial : std::min(ts.dt_max, limit);
  if (sc_.scheme == Scheme::Classic && !use_implicit_viscosity(dt))
    dt = std::min(dt, explicit_viscosity_limit(consts_, props_.min_density, props_.max_viscosity));
  if (!sigma_.empty()) {
    // Over the particles that feel surface tension, at their viscosity now.
    double rho_min = std::numeric_limits<double>::infinity(), eta_min = rho_min, sigma_max = 0.0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.role[i] != ParticleRole::Fluid || sigma_[ps.material[i]] <= 0.0) continue;
      rho_min = std::min(rho_min, props_.density[i]);
      eta_min = std::min(eta_min, props_.viscosity[i]);
      sigma_max = std::max(sigma_max, sigma_[ps.material[i]]);
    }
    if (sigma_max > 0.0)
      dt = std::min(dt, capillary_time_step(consts_.spacing, rho_min, eta_min, sigma_max,
                                            sc_.surface_tension.time_step_factor));
  }
  // Land exactly on frame times and on the end time by spreading the rest
  // evenly over the steps still needed, never by one short step: with the
  // classic density term (pressure.density_step_factor = 0), which scales
  // with the step's own 1/dt^2, a sliver of a step before each frame kicks
  // the pressure.
  if (target > 0) {
    const double steps = std::ceil(target / dt - 1e-9);
    dt = target / std::max(1.0, steps);
  }
  return {dt, limit};
}

double Simulation::density_step(double dt, double stability_limit) const {
  const PressureSettings& p = sc_.pressure;
  if (p.density_step_factor == 0.0 || p.density_step_ratio == 1.0) return dt;  // the classic form
  // A fluid at rest has no Courant limit to speak of, but its pressure
  // still carries its weight, and the density error that does so grows
  // with dt_s^2: the cap is the time in which the pressure's largest
  // acceleration moves a particle factor^2 / 2 of a spacing.
  const double a = state_.last_pressure_accel;
  double dts = stability_limit;
  if (a > 0) dts = std::min(dts, p.density_step_factor * std::sqrt(consts_.spacing / a));
  // Viscosity damps a velocity over a spacing within the explicit limit
  // rho l0^2 / (2 d eta) (of the least viscous particle): past it the kicks
  // the density term gives die out anyway, and a longer dt_s would only let
  // the density error pile up (a quasi-static UCT would compact).
  dts = std::min(dts, explicit_viscosity_limit(consts_, props_.reference_density, props_.min_viscosity));
  // Where nothing binds (no motion and no pressure) the step is all there
  // is to go by; and never more than the ratio's steps: the density error
  // piles up over the steps of one dt_s.
  return std::isfinite(dts) ? std::clamp(dts, dt, std::max(dt, p.density_step_ratio * dt)) : dt;
}

void Simulation::advance_fluid(double dt) {
  ParticleSet& ps = state_.particles;
  nl_.drop_near();  // its rows hold for the positions before the move
  const bool three_d = sc_.dimension == 3;
  parallel_for(ps.size(), [&](std::size_t i) {
    if (ps.role[i] != ParticleRole::Fluid) return;
    ps.x[i] += dt * ps.vx[i];
    ps.y[i] += dt * ps.vy[i];
    if (three_d) ps.z[i] += dt * ps.vz[i];
  });
}

void Simulation::move_walls(double dt) {
  nl_.drop_near();
  advance_moving_walls(sc_, state_.particles, state_.time, dt, state_.body_displacement);
}

void Simulation::check_state() const {
  const ParticleSet& ps = state_.particles;
  // 0: fine, 1: a non-finite value, 2: outside the domain.
  const auto fault = [&](std::size_t i) {
    if (ps.role[i] != ParticleRole::Fluid) return 0;
    const double s = ps.x[i] + ps.y[i] + ps.z[i] + ps.vx[i] + ps.vy[i] + ps.vz[i] + ps.pressure[i];
    if (!std::isfinite(s)) return 1;
    const double p[3] = {ps.x[i], ps.y[i], ps.z[i]};
    for (int a = 0; a < sc_.dimension; ++a)
      if (!domain_.periodic[a] && (p[a] < domain_.lo[a] || p[a] > domain_.hi[a])) return 2;
    return 0;
  };
  // The check runs every step and almost always passes: a parallel pass
  // looks, and only a failed one collects the ids, in order.
  if (parallel_max(ps.size(), [&](std::size_t i) { return double(fault(i)); }) == 0.0) return;
  std::vector<std::uint32_t> bad_value, outside;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const int f = fault(i);
    if (f == 1) bad_value.push_back(ps.id[i]);
    if (f == 2) outside.push_back(ps.id[i]);
  }
  auto ids = [](std::vector<std::uint32_t> v) {
    std::sort(v.begin(), v.end());
    const std::size_t shown = std::min<std::size_t>(v.size(), 10);
    return fmt::format("{}{}", fmt::join(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(shown), ", "),
                       v.size() > shown ? fmt::format(" and {} more", v.size() - shown) : "");
  };
  if (!bad_value.empty())
    throw NumericalFault(fmt::format("step {}, t = {:.6g} s: non-finite position, velocity or pressure on {} particle(s), ids {}",
                                     state_.step, state_.time, bad_value.size(), ids(bad_value)),
                         bad_value);
  if (!outside.empty())
    throw NumericalFault(fmt::format("step {}, t = {:.6g} s: {} particle(s) left the domain, ids {}", state_.step,
                                     state_.time, outside.size(), ids(outside)),
                         outside);
}

const StepReport& Simulation::step() {
  ParticleSet& ps = state_.particles;
  report_ = StepReport{};
  const StepChoice choice = choose_dt();
  const double dt = choice.dt;
  if (dt < sc_.time_step.dt_min && sc_.end_time - state_.time > sc_.time_step.dt_min)
    throw NumericalFault(fmt::format("step {}, t = {:.6g} s: the step size {:.3g} s fell below dt_min = {:.3g} s",
                                     state_.step, state_.time, dt, sc_.time_step.dt_min));
  report_.dt = dt;
  report_.density_dt = density_step(dt, choice.stability_limit);
  u0x_.resize(ps.size());
  u0y_.resize(ps.size());
  u0z_.resize(ps.size());
  parallel_for(ps.size(), [&](std::size_t i) {
    u0x_[i] = ps.vx[i];
    u0y_[i] = ps.vy[i];
    u0z_[i] = ps.vz[i];
  });
  inflow_.begin_step(ps, state_.time, dt);
  if (sc_.scheme == Scheme::Consistent)
    step_consistent(dt);
  else
    step_classic(dt);
  auto t0 = Clock::now();
  inflow_.hold_positions(ps);
  wrap_periodic();

  // Largest velocity change and speed of the fluid, in one pass.
  double a_max = 0.0, u_max = 0.0;
  const auto n = static_cast<std::int64_t>(ps.size());
#pragma omp parallel for schedule(static) reduction(max : a_max, u_max) if (ps.size() > kParallelMinItems)
  for (std::int64_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (ps.role[i] != ParticleRole::Fluid) continue;
    const double dx = ps.vx[i] - u0x_[i], dy = ps.vy[i] - u0y_[i], dz = ps.vz[i] - u0z_[i];
    a_max = std::max(a_max, dx * dx + dy * dy + dz * dz);
    u_max = std::max(u_max, ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i] + ps.vz[i] * ps.vz[i]);
  }
  state_.last_max_accel = std::sqrt(a_max) / dt;
  report_.max_speed = std::sqrt(u_max);
  state_.time += dt;
  state_.dt = dt;
  ++state_.step;
  // Particles leave and enter only here, between steps: within a step the
  // indices (and the saved u^n) stay valid.
  inflow_.end_step(state_);
  check_state();
  report_.t_other += seconds_since(t0);

  // 5. Neighbours of x^{n+1}, sorted by cell, for the next step.
  t0 = Clock::now();
  rebuild_neighbors(true);
  number_density_stale_ = true;
  if (sc_.scheme == Scheme::Classic) update_shear_rates();
  report_.t_neighbors += seconds_since(t0);
  return report_;
}

void Simulation::refresh_number_density() const {
  if (!number_density_stale_) return;
  number_density_stale_ = false;
  // Simulation objects are never const themselves, so writing the state's
  // own cache through a const member is defined.
  auto& ps = const_cast<ParticleSet&>(state_.particles);
  number_density(ps, nl_, consts_.r_nd, ps.number_density);
}

void Simulation::apply_surface_tension(double dt) {
  if (sigma_.empty()) return;
  const auto t0 = Clock::now();
  surface_tension_.compute(state_.particles, nl_, props_, consts_, sigma_);
  surface_tension_.add_to_velocities(state_.particles, dt);
  report_.t_surface_tension += seconds_since(t0);
}

LinearSolveSettings Simulation::pressure_solve_settings() const {
  LinearSolveSettings s = solve_settings(sc_.pressure.tolerance, sc_.pressure.max_iterations,
                                         sc_.pressure.preconditioner, kPressureAmgMinRows);
  s.max_setup_reuse = sc_.pressure.preconditioner_reuse;
  if (sc_.dimension == 2) s.amg.strength_threshold = kPressureAmgStrength2d;
  return s;
}

void Simulation::step_classic(double dt) {
  ParticleSet& ps = state_.particles;

  // 1. Predictor: surface tension, gravity and viscosity on the positions x^n.
  apply_surface_tension(dt);
  auto t0 = Clock::now();
  report_.implicit_viscosity = use_implicit_viscosity(dt * 1.000001);
  report_.viscosity = viscosity_.apply(ps, nl_, props_, consts_, sc_.gravity, dt, report_.implicit_viscosity,
                                       solve_settings(sc_.viscosity.tolerance, sc_.viscosity.max_iterations, sc_.viscosity.preconditioner));
  report_.t_viscosity = seconds_since(t0);
  if (!report_.viscosity.converged && !sc_.pressure.continue_on_failure)
    throw NumericalFault(fmt::format(
        "step {}, t = {:.6g} s: the implicit viscosity solve did not converge "
        "(relative residual {:.3g} after {} iterations, tolerance {:.3g}). {}",
        state_.step, state_.time, report_.viscosity.relative_residual, report_.viscosity.iterations,
        sc_.viscosity.tolerance, unconverged_hint("viscosity", sc_.viscosity.max_iterations)));

  // 2. Move to x* = x^n + dt u*; walls follow their prescribed motion, and
  // the particles held at an inlet move at its velocity.
  inflow_.hold_velocities(ps);
  advance_fluid(dt);
  move_walls(dt);
  wrap_periodic();

  // 3. Pressure on x*: the neighbour list is rebuilt without sorting, so
  // particle indices (and the saved u^n) stay valid within the step.
  t0 = Clock::now();
  rebuild_neighbors(false);
  number_density(ps, nl_, consts_.r_nd, ps.number_density);
  number_density_stale_ = false;
  report_.t_neighbors += seconds_since(t0);
  report_.pressure = pressure_.solve(ps, nl_, props_, consts_, sc_.pressure, dt, report_.density_dt,
                                     pressure_solve_settings());
  report_.t_pressure_assembly = pressure_.assembly_seconds();
  report_.t_pressure_solve = pressure_.solve_seconds();
  report_.surface_particles = pressure_.surface_count();
  if (!report_.pressure.converged && !sc_.pressure.continue_on_failure)
    throw NumericalFault(
        fmt::format("step {}, t = {:.6g} s: the pressure solve did not converge "
                    "(relative residual {:.3g} after {} iterations, tolerance {:.3g}). {}",
                    state_.step, state_.time, report_.pressure.relative_residual, report_.pressure.iterations,
                    sc_.pressure.tolerance, unconverged_hint("pressure", sc_.pressure.max_iterations)));

  // 4. Correction, then the collision term.
  t0 = Clock::now();
  const double moved = pressure_.correct(ps, nl_, props_, consts_, sc_.pressure, dt);
  state_.last_pressure_accel = moved / (dt * dt);  // |dt^2 grad p / rho|, the largest
  // The correction moved the particles: the near rows no longer hold every
  // pair within r_nd, the full rows still do; the near rows still hold every
  // pair within r_nd - 2 moved, which the collision term's 0.5 l0 is well
  // inside (it reads ~13 entries a row in 2-D instead of ~30).
  nl_.shrink_near(moved);
  if (sc_.collision.enabled) report_.collisions = collision_.apply(ps, nl_, props_, consts_, sc_.collision, dt);
  nl_.drop_near();  // the collision term moved them again
  if (sc_.shifting.enabled) {
    // Shifting reaches r_nd only: the near rows filtered anew at the moved
    // positions give it the same pairs in the same order as the full rows
    // (bit for bit), without its filter's unpredictable branch. 2-D only:
    // in 3-D (~119 entries a row, ~37 within r_nd) the refilter costs more
    // than it saves (3-D dam break t_other 0.30 -> 0.39 s; the pair loop's
    // packed blocks hand shifting only the pairs within r_nd anyway).
    // Only the rows shifting reads (fluid, off the surface): a third fewer
    // (docs/PERFORMANCE.md, 2026-12-22).
    if (keeps_near_rows() && sc_.dimension == 2) {
      ParticleShifting::moving_rows(ps, pressure_.surface(), shifted_rows_);
      nl_.refilter_near(ps, consts_.r_nd, shifted_rows_);
    }
    shifting_.apply(ps, nl_, consts_, sc_.shifting, pressure_.surface());
    nl_.drop_near();
  }
  wrap_periodic();
  // Counted with the rest of the step (it was in no phase, so the phases
  // summed to 80 % of a 2-D dam-break step).
  report_.t_other = seconds_since(t0);
}

void Simulation::step_consistent(double dt) {
  ParticleSet& ps = state_.particles;
  apply_surface_tension(dt);
  auto t0 = Clock::now();
  StokesResult res = stokes_.solve(ps, nl_, props_, consts_, sc_.gravity, dt, sc_.consistent, fixed_components(),
                                  *wall_distance_, state_.body_displacement);
  if (state_.step == 0 && shear_dependent_) {
    // The first step has no previous shear rate to lag: every Bingham
    // particle would start rigid, and a soil that should flow would carry
    // its rigid-state stress for one step (a false peak at the first strain
    // increment). One more solve with the rates of the first gives the step
    // the state of its own flow. Later steps lag by one step, as tested.
    refresh_properties();
    ps.vx = u0x_;
    ps.vy = u0y_;
    ps.vz = u0z_;
    if (!sigma_.empty()) surface_tension_.add_to_velocities(ps, dt);
    res = stokes_.solve(ps, nl_, props_, consts_, sc_.gravity, dt, sc_.consistent, fixed_components(),
                        *wall_distance_, state_.body_displacement);
  }
  report_.t_viscosity = seconds_since(t0);
  report_.implicit_viscosity = true;
  report_.viscosity = res.velocity;
  report_.pressure = res.pressure;
  if ((!res.velocity.converged || !res.pressure.converged) && !sc_.pressure.continue_on_failure)
    throw NumericalFault(fmt::format(
        "step {}, t = {:.6g} s: the coupled velocity-pressure solve did not converge (velocity: relative "
        "residual {:.3g} after {} CG iterations, tolerance {:.3g}; divergence {:.3g} after {} pressure "
        "updates, tolerance {:.3g}). {}",
        state_.step, state_.time, res.velocity.relative_residual, res.velocity.iterations,
        sc_.consistent.tolerance, res.pressure.relative_residual, res.pressure.iterations,
        sc_.consistent.divergence_tolerance,
        !res.velocity.converged
            ? unconverged_hint("solver", sc_.consistent.max_iterations)
            : fmt::format(
                  "Raise solver.max_pressure_iterations (now {}) or solver.penalty (now {:g}: fewer "
                  "pressure updates, each velocity solve harder); a fluid that starts from rest needs "
                  "the most, as its divergence is measured against a shear rate near zero; {}",
                  sc_.consistent.max_pressure_iterations, sc_.consistent.penalty, kGoOnHint)));
  // Forces now, while the particle order matches the solve.
  consistent_forces_.assign(sc_.bodies.size(), BodyForce{});
  const auto& fp = stokes_.reaction_pressure();
  const auto& fv = stokes_.reaction_viscous();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] == ParticleRole::Fluid) continue;
    BodyForce& f = consistent_forces_[ps.body[i]];
    f.pressure = f.pressure + fp[i];
    f.viscous = f.viscous + fv[i];
  }
  advance_fluid(dt);
  move_walls(dt);
  wrap_periodic();
}

std::vector<BodyForce> Simulation::body_forces() const {
  if (sc_.scheme == Scheme::Consistent) return consistent_forces_;
  return measure_body_forces(state_.particles, nl_, props_, consts_, wall_patches_, sc_.bodies.size(),
                             viscosity_.no_slip_surface());
}

void Simulation::write_fault_particles(const std::vector<std::uint32_t>& ids) const {
  if (opt_.out_dir.empty() || ids.empty()) return;
  // Only the particles involved, beside the frames: found at once in ParaView.
  ParticleSet involved = state_.particles;
  const std::unordered_set<std::uint32_t> wanted(ids.begin(), ids.end());
  std::vector<unsigned char> remove(involved.size());
  for (std::size_t i = 0; i < involved.size(); ++i) remove[i] = wanted.count(involved.id[i]) ? 0 : 1;
  involved.erase_flagged(remove);
  write_vtu(opt_.out_dir / "fault_particles.vtu", involved, state_.time);
}

std::vector<std::uint8_t> Simulation::free_surface() const {
  refresh_number_density();  // the number_density criterion reads them
  std::vector<std::uint8_t> flags;
  detect_free_surface(state_.particles, nl_, consts_, sc_.pressure, flags);
  return flags;
}

void Simulation::write_frame() {
  if (!frames_) return;
  // A fault inside a step leaves the clock where the last frame was taken:
  // that frame is this state already.
  if (frames_->frame_count() > 0 && frames_->last_time() >= state_.time) return;
  refresh_number_density();
  const ParticleSet& ps = state_.particles;
  // Inlets and outlets change the count too: detected on the state shown.
  const std::vector<std::uint8_t> flags = free_surface();
  const std::vector<double> surface(flags.begin(), flags.end());
  std::vector<double> viscosity(ps.size(), 0.0), state(ps.size(), 0.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] != ParticleRole::Fluid) continue;
    viscosity[i] = props_.viscosity[i];
    state[i] = static_cast<double>(flow_state(i));
  }
  // flow_state: 0 Newtonian (and walls), 1 rigid, 2 fluid (yielded);
  // inlet_buffer: k + 1 while held at inlet k, else 0.
  const std::vector<double> buffer(ps.inlet_buffer.begin(), ps.inlet_buffer.end());
  std::vector<PointField> fields = {{"free_surface", 1, surface},
                                    {"shear_rate", 1, ps.shear_rate},
                                    {"viscosity", 1, viscosity},
                                    {"flow_state", 1, state},
                                    {"inlet_buffer", 1, buffer}};
  if (!sigma_.empty()) {
    // The curvature of the surface-tension force on these positions [1/m]
    // (the next step computes the same again).
    surface_tension_.compute(ps, nl_, props_, consts_, sigma_);
    fields.push_back({"curvature", 1, surface_tension_.curvature()});
  }
  frames_->write(ps, state_.time, fields);
  state_.frames_written = frames_->frame_count();
  while (state_.next_frame_time <= state_.time + 1e-12 * std::max(1.0, sc_.end_time))
    state_.next_frame_time += sc_.frame_interval;
}

void Simulation::open_log() {
  std::vector<CsvColumn> cols = {{"time", "s"},
                                 {"step", "-"},
                                 {"dt", "s"},
                                 {"pressure_iterations", "-"},
                                 {"pressure_residual", "-"},
                                 {"viscosity_iterations", "-"},
                                 {"viscosity_residual", "-"},
                                 {"implicit_viscosity", "-"},
                                 {"surface_particles", "-"},
                                 {"collisions", "-"},
                                 {"max_speed", "m/s"},
                                 {"density_dt", "s"}};
  const std::string force_unit = sc_.dimension == 2 ? "N/m" : "N";
  for (const auto& b : sc_.bodies) {
    if (b.role == BodyRole::Fluid) continue;
    for (const char* part : {"pressure", "viscous"})
      for (int a = 0; a < sc_.dimension; ++a)
        cols.push_back({fmt::format("{}_force_{}_{}", b.name, "xyz"[a], part), force_unit});
  }
  // Inflow and outflow: cumulative particle counts, and the mass that
  // crossed in the step over the step size (a layer at a time, so spiky).
  const std::string mass_flow_unit = sc_.dimension == 2 ? "kg/(s*m)" : "kg/s";
  cols.push_back({"fluid_particles", "-"});
  for (const auto& in : sc_.inlets) {
    cols.push_back({fmt::format("{}_emitted", in.name), "-"});
    cols.push_back({fmt::format("{}_mass_flow", in.name), mass_flow_unit});
  }
  for (const auto& out : sc_.outlets) {
    cols.push_back({fmt::format("{}_removed", out.name), "-"});
    cols.push_back({fmt::format("{}_mass_flow", out.name), mass_flow_unit});
  }
  for (const char* t : {"t_neighbors", "t_viscosity", "t_pressure_assembly", "t_pressure_solve", "t_other"})
    cols.push_back({t, "s"});
  if (!sigma_.empty()) cols.push_back({"t_surface_tension", "s"});
  cols.push_back({"wall_time", "s"});
  if (resumed_)
    log_.emplace(CsvWriter::continue_after(opt_.out_dir / "log.csv", std::move(cols), state_.log_rows));
  else
    log_.emplace(opt_.out_dir / "log.csv", std::move(cols));
}

void Simulation::log_row(double wall_seconds) {
  if (!log_) return;
  const StepReport& r = report_;
  std::vector<double> row = {state_.time,
                             double(state_.step),
                             r.dt,
                             double(r.pressure.iterations),
                             r.pressure.relative_residual,
                             double(r.viscosity.iterations),
                             r.viscosity.relative_residual,
                             r.implicit_viscosity ? 1.0 : 0.0,
                             double(r.surface_particles),
                             double(r.collisions),
                             r.max_speed,
                             r.density_dt};
  const auto forces = body_forces();
  for (std::size_t b = 0; b < sc_.bodies.size(); ++b) {
    if (sc_.bodies[b].role == BodyRole::Fluid) continue;
    for (const Vec3* v : {&forces[b].pressure, &forces[b].viscous})
      for (int a = 0; a < sc_.dimension; ++a) row.push_back((*v)[a]);
  }
  row.push_back(double(state_.particles.count(ParticleRole::Fluid)));
  // The row at t = 0 comes before any step: nothing has crossed yet.
  const FlowReport& flow = inflow_.last_report();
  const double per_dt = state_.step > 0 && r.dt > 0 ? 1.0 / r.dt : 0.0;
  for (std::size_t k = 0; k < sc_.inlets.size(); ++k) {
    row.push_back(double(state_.inlets[k].particles));
    row.push_back(state_.step > 0 ? flow.emitted_mass[k] * per_dt : 0.0);
  }
  for (std::size_t o = 0; o < sc_.outlets.size(); ++o) {
    row.push_back(double(state_.outlets[o].particles));
    row.push_back(state_.step > 0 ? flow.removed_mass[o] * per_dt : 0.0);
  }
  for (double t : {r.t_neighbors, r.t_viscosity, r.t_pressure_assembly, r.t_pressure_solve, r.t_other}) row.push_back(t);
  if (!sigma_.empty()) row.push_back(r.t_surface_tension);
  row.push_back(wall_seconds);
  log_->row(row);
  ++state_.log_rows;
}

bool Simulation::at_resumable_step() const {
  return sc_.scheme != Scheme::Classic || pressure_.next_solve_is_fresh(pressure_solve_settings());
}

bool Simulation::checkpoint_due() const {
  if (!opt_.checkpoints) return false;
  const CheckpointPolicy& p = *opt_.checkpoints;
  if (p.every_steps > 0 && state_.step >= checkpoint_step_ + p.every_steps) return true;
  return p.every_seconds > 0 && seconds_since(checkpoint_clock_) >= p.every_seconds;
}

void Simulation::save_checkpoint() {
  checkpoint_step_ = state_.step;
  checkpoint_clock_ = Clock::now();
  if (!opt_.checkpoints || opt_.out_dir.empty()) return;
  refresh_number_density();
  CheckpointSections sections;
  if (opt_.checkpoint_sections) opt_.checkpoint_sections(sections);
  // The rows the checkpoint counts must be on the disk before it is.
  if (log_) log_->sync();
  CheckpointStore store(opt_.out_dir / "checkpoints", opt_.checkpoints->keep);
  try {
    last_checkpoint_ = store.save(opt_.checkpoints->identity, state_, sections);
  } catch (const RuntimeFailure& e) {
    throw RuntimeFailure(fmt::format("step {}, t = {:.6g} s: the checkpoint could not be written: {}{}", state_.step,
                                     state_.time, e.what(),
                                     last_checkpoint_.empty()
                                         ? std::string()
                                         : fmt::format("\nthe last good checkpoint is {}", last_checkpoint_.string())));
  }
}

RunStatus Simulation::run() {
  const auto start = Clock::now();
  if (!opt_.out_dir.empty()) {
    if (resumed_)
      frames_.emplace(FrameWriter::continue_after(opt_.out_dir, state_.frames_written));
    else
      frames_.emplace(opt_.out_dir);
    open_log();
  }
  Progress progress(sc_.end_time, opt_.quiet);
  const double eps = 1e-12 * std::max(1.0, sc_.end_time);
  bool stopped = false;
  if (!resumed_) {
    // The state a resumed run starts from was logged and observed by the
    // run that wrote the checkpoint.
    write_frame();
    log_row(0.0);
    stopped = opt_.observer && !opt_.observer(*this);
  }
  checkpoint_step_ = state_.step;
  checkpoint_clock_ = Clock::now();
  bool stop_noted = false;
  try {
    while (!stopped && state_.time < sc_.end_time - eps) {
      step();
      log_row(seconds_since(start));
      stopped = opt_.observer && !opt_.observer(*this);
      if (stopped || state_.time >= state_.next_frame_time - eps || state_.time >= sc_.end_time - eps) write_frame();
      progress.update(state_.time, state_.step, report_);
      if (stopped) break;
      // A checkpoint waits for a step it resumes from bit for bit: at most
      // pressure.preconditioner_reuse steps (at once where nothing is
      // carried over).
      if (!at_resumable_step()) {
        if (stop_requested() && !stop_noted) {
          stop_noted = true;
          progress.note(fmt::format(
              "stop requested: going on for up to {} steps, to the next fresh set-up of the pressure solve's "
              "AMG hierarchy, where a checkpoint resumes bitwise (a second signal stops at once)",
              sc_.pressure.preconditioner_reuse));
        }
        continue;
      }
      if (const int sig = stop_requested()) {
        // Between steps, so the checkpoint is a state the run passes through.
        interrupt_signal_ = sig;
        save_checkpoint();
        progress.finish(state_.time, state_.step, "interrupted");
        return RunStatus::Interrupted;
      }
      if (checkpoint_due()) save_checkpoint();
    }
  } catch (const NumericalFault& e) {
    write_frame();  // the state at the fault, for a look in ParaView
    write_fault_particles(e.particle_ids);
    progress.finish(state_.time, state_.step, "failed");
    throw;
  }
  progress.finish(state_.time, state_.step, stopped ? "stopped" : "completed");
  return stopped ? RunStatus::Stopped : RunStatus::Completed;
}

}  // namespace mpsoil
