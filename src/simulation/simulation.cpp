#include "simulation/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/parallel.hpp"
#include "core/stopwatch.hpp"
#include "mps/operators.hpp"
#include "scenario/frame_format_setting.hpp"
#include "simulation/body_motion.hpp"
#include "simulation/state_check.hpp"
#include "simulation/stop_request.hpp"

namespace mpsoil {

Simulation::Simulation(const Scenario& scenario, SimulationOptions options)
    : sc_(scenario),
      opt_(std::move(options)),
      setup_(build_particles(scenario)),
      state_(scenario.dimension),
      inflow_(scenario) {
  consts_ = make_mps_constants(sc_);
  domain_ = domain_of(sc_);
  if (opt_.resume_from) {
    check_resumable(*opt_.resume_from);
    state_ = *opt_.resume_from;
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
  // What the scheme derives from the set-up (wall patches and surfaces, by
  // particle id) comes from the set-up particles, fresh or resumed alike.
  const SchemeSetup scheme_setup{.dimension = sc_.dimension,
                                 .gravity = sc_.gravity,
                                 .constants = consts_,
                                 .domain = domain_,
                                 .materials = sc_.materials,
                                 .bodies = sc_.bodies,
                                 .initial_particles = &setup_.particles,
                                 .sections = &sc_.sections};
  scheme_ = find_solver_scheme(sc_.scheme)->create(scheme_setup);
  surface_detection_ = read_free_surface_settings(params::section(sc_.sections, "pressure"));
  if (sc_.surface_tension.enabled) {
    for (const auto& m : sc_.materials) sigma_.push_back(m.surface_tension);
    if (std::all_of(sigma_.begin(), sigma_.end(), [](double s) { return s <= 0.0; })) sigma_.clear();
  }
  // A resumed state is already wrapped and sorted by cell (each step ends
  // so, and the sort is stable), so this gives the neighbours and number
  // densities the interrupted run had.
  ParticleSet& ps = state_.particles;
  wrap_periodic();
  rebuild_neighbors(true);
  number_density(ps, nl_, consts_.r_nd, ps.number_density);
}

void Simulation::check_resumable(const SimulationState& from) const {
  // Inlets and outlets change the fluid count; walls are never made or removed.
  const bool flow = !inflow_.empty();
  const auto fixed = [](const ParticleSet& p) { return p.size() - p.count(ParticleRole::Fluid); };
  if (from.particles.dimension() == sc_.dimension && fixed(from.particles) == fixed(setup_.particles) &&
      (flow || from.particles.size() == setup_.particles.size()) &&
      from.body_displacement.size() == sc_.bodies.size() && from.inlets.size() == sc_.inlets.size() &&
      from.outlets.size() == sc_.outlets.size())
    return;
  throw InputError(fmt::format(
      "--resume: the checkpoint holds {} particles ({} wall and dummy) in {}-D, {} bodies, "
      "{} inlets and {} outlets; the scenario makes {} ({} wall and dummy) in {}-D, {} "
      "bodies, {} inlets and {} outlets",
      from.particles.size(), fixed(from.particles), from.particles.dimension(), from.body_displacement.size(),
      from.inlets.size(), from.outlets.size(), setup_.particles.size(), fixed(setup_.particles),
      sc_.dimension, sc_.bodies.size(), sc_.inlets.size(), sc_.outlets.size()));
}

void Simulation::rebuild_neighbors(bool sort) {
  // 3-D: cells of half the radius (reach 2), ~470 candidates a particle
  // instead of ~800 at 3.1 l0, a faster neighbour phase; in 2-D (~60
  // instead of ~86) the list build got no faster (phase times:
  // scripts/bench-phases.sh).
  grid_.build(state_.particles, consts_.r_max, &domain_, sort, sc_.dimension == 3 ? 2 : 1);
  // Most passes of a step reach r_nd only (number density, gradient,
  // surface detection), about two thirds of the list's radius. The near
  // rows, kept whenever r_nd is inside the list's radius, cost one more
  // compare and compressed store per four candidates of the scan, less
  // than they save in 2-D and in 3-D (~37 of ~119 entries a row; phase
  // times: scripts/bench-phases.sh).
  nl_.build(state_.particles, grid_, consts_.r_max, consts_.r_nd < consts_.r_max ? consts_.r_nd : 0.0);
  if (sort) {
    refresh_properties();
  } else {
    // Unsorted (a list within a step): the particles kept their order,
    // materials and shear rates since the last sorted build, so only the
    // wall densities, which depend on the neighbours, are redone.
    set_wall_densities(state_.particles, nl_, consts_.r_lap, props_);
  }
}

void Simulation::refresh_properties() {
  update_properties(sc_.materials, sc_.bodies, state_.particles, state_.particles.shear_rate, props_);
  set_wall_densities(state_.particles, nl_, consts_.r_lap, props_);
}

void Simulation::rebuild_neighbors_in_place() {
  rebuild_neighbors(false);
  number_density(state_.particles, nl_, consts_.r_nd, state_.particles.number_density);
  number_density_stale_ = false;
}

FlowState Simulation::flow_state(std::size_t i) const {
  const ParticleSet& ps = state_.particles;
  if (ps.role[i] != ParticleRole::Fluid) return FlowState::Newtonian;
  const MaterialModel& model = *sc_.materials[ps.material[i]].instance;
  // A soil with a stress memory has yielded where its last step returned
  // the stress to the yield surface.
  if (model.stress_memory()) return ps.elastic_ratio[i] < 1.0 ? FlowState::Fluid : FlowState::Rigid;
  return model.state(ps.shear_rate[i]);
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

Simulation::StepChoice Simulation::choose_dt() const {
  const auto& ts = sc_.time_step;
  const ParticleSet& ps = state_.particles;
  const double u_max = std::sqrt(parallel_max(
      ps.size(), [&](std::size_t i) { return ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i] + ps.vz[i] * ps.vz[i]; }));
  double limit = std::numeric_limits<double>::infinity();
  if (u_max > 0) limit = ts.courant * consts_.spacing / u_max;
  limit = std::min(limit, scheme_->stability_limit(state_, ts.courant));
  // The first step: dt_initial as given, unless it would overrun the first
  // frame or the end time (then it lands on them like any other step).
  const double to_end = sc_.end_time - state_.time;
  const double to_frame = state_.next_frame_time - state_.time;
  const double target = (to_frame > 0 && to_frame < to_end) ? to_frame : to_end;
  if (state_.step == 0 && ts.dt_initial > 0 && !(target > 0 && ts.dt_initial > target))
    return {ts.dt_initial, limit};
  double dt = state_.step == 0 && ts.dt_initial > 0 ? ts.dt_initial : std::min(ts.dt_max, limit);
  dt = capillary_limit(scheme_->limit_step(dt, props_));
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

double Simulation::capillary_limit(double dt) const {
  if (sigma_.empty()) return dt;
  // Over the particles that feel surface tension, at their viscosity now.
  const ParticleSet& ps = state_.particles;
  double rho_min = std::numeric_limits<double>::infinity(), eta_min = rho_min, sigma_max = 0.0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] != ParticleRole::Fluid || sigma_[ps.material[i]] <= 0.0) continue;
    rho_min = std::min(rho_min, props_.density[i]);
    eta_min = std::min(eta_min, props_.viscosity[i]);
    sigma_max = std::max(sigma_max, sigma_[ps.material[i]]);
  }
  if (sigma_max <= 0.0) return dt;
  return std::min(dt, capillary_time_step(consts_.spacing, rho_min, eta_min, sigma_max,
                                          sc_.surface_tension.time_step_factor));
}

void Simulation::move_particles(double dt) {
  ParticleSet& ps = state_.particles;
  inflow_.hold_velocities(ps);
  nl_.drop_near();  // its rows hold for the positions before the move
  const bool three_d = sc_.dimension == 3;
  parallel_for(ps.size(), [&](std::size_t i) {
    if (ps.role[i] != ParticleRole::Fluid) return;
    ps.x[i] += dt * ps.vx[i];
    ps.y[i] += dt * ps.vy[i];
    if (three_d) ps.z[i] += dt * ps.vz[i];
  });
  advance_moving_walls(sc_, state_.particles, state_.time, dt, state_.body_displacement);
  wrap_periodic();
}

void Simulation::hold_inlet_velocities() { inflow_.hold_velocities(state_.particles); }

std::span<const double> Simulation::start_velocity(int axis) const {
  return axis == 0 ? u0x_ : axis == 1 ? u0y_ : u0z_;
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
  u0x_.resize(ps.size());
  u0y_.resize(ps.size());
  u0z_.resize(ps.size());
  parallel_for(ps.size(), [&](std::size_t i) {
    u0x_[i] = ps.vx[i];
    u0y_[i] = ps.vy[i];
    u0z_[i] = ps.vz[i];
  });
  inflow_.begin_step(ps, state_.time, dt);
  scheme_->step(*this, dt, choice.stability_limit);
  finish_step(dt);
  return report_;
}

void Simulation::finish_step(double dt) {
  ParticleSet& ps = state_.particles;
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
  check_state(ps, domain_, sc_.dimension, state_.step, state_.time);
  report_.t_other += seconds_since(t0);

  // Neighbours of x^{n+1}, sorted by cell, for the next step.
  t0 = Clock::now();
  rebuild_neighbors(true);
  number_density_stale_ = true;
  scheme_->after_neighbor_rebuild(*this);
  report_.t_neighbors += seconds_since(t0);
}

void Simulation::refresh_number_density() const {
  if (!number_density_stale_) return;
  number_density_stale_ = false;
  // Simulation objects are never const themselves, so writing the state's
  // own cache through a const member is defined.
  auto& ps = const_cast<ParticleSet&>(state_.particles);
  number_density(ps, nl_, consts_.r_nd, ps.number_density);
}

void Simulation::apply_surface_tension(double dt, bool recompute) {
  if (sigma_.empty()) return;
  if (!recompute) {
    surface_tension_.add_to_velocities(state_.particles, dt);
    return;
  }
  const auto t0 = Clock::now();
  surface_tension_.compute(state_.particles, nl_, props_, consts_, sigma_);
  surface_tension_.add_to_velocities(state_.particles, dt);
  report_.t_surface_tension += seconds_since(t0);
}

std::vector<BodyForce> Simulation::body_forces() const { return scheme_->body_forces(state_, nl_, props_); }

std::vector<std::uint8_t> Simulation::free_surface() const {
  refresh_number_density();  // the number_density criterion reads them
  std::vector<std::uint8_t> flags;
  detect_free_surface(state_.particles, nl_, consts_, surface_detection_, flags);
  return flags;
}

void Simulation::log_row(double wall_seconds) {
  if (!log_) return;
  log_->row(state_, report_, inflow_.last_report(), body_forces(), wall_seconds);
  ++state_.log_rows;
}

RunStatus Simulation::run() {
  const auto start = Clock::now();
  if (!opt_.out_dir.empty()) {
    if (resumed_)
      frames_.emplace(FrameWriter::continue_after(opt_.out_dir, state_.frames_written));
    else
      frames_.emplace(opt_.out_dir);
    frames_->set_format(read_frame_format(sc_.sections));
    log_.emplace(sc_, opt_.out_dir, resumed_, state_, !sigma_.empty());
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
      if (opt_.progress_hook)
        opt_.progress_hook(
            {.step = state_.step, .time = state_.time, .end_time = sc_.end_time, .dt = report_.dt});
      if (stopped) break;
      if (between_steps(progress, stop_noted)) return RunStatus::Interrupted;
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

bool Simulation::between_steps(Progress& progress, bool& stop_noted) {
  // A checkpoint waits for a step it resumes from bit for bit (at once
  // where the scheme carries nothing over).
  if (!at_resumable_step()) {
    if (stop_requested() && !stop_noted) {
      stop_noted = true;
      progress.note(fmt::format(
          "stop requested: {}, where a checkpoint resumes bitwise (a second signal stops at once)",
          scheme_->wait_note()));
    }
    return false;
  }
  if (const int sig = stop_requested()) {
    // Between steps, so the checkpoint is a state the run passes through.
    interrupt_signal_ = sig;
    save_checkpoint();
    progress.finish(state_.time, state_.step, "interrupted");
    return true;
  }
  if (checkpoint_due()) save_checkpoint();
  return false;
}

}  // namespace mpsoil
