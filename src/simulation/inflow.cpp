#include "simulation/inflow.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "geometry/nozzle.hpp"

namespace mpsoil {

Inflow::Inflow(const Scenario& sc) : sc_(sc) {
  const double volume = std::pow(sc.spacing, sc.dimension);  // l0^d [m^3; m^2 per unit depth in 2-D]
  for (const InletSpec& in : sc.inlets) {
    exits_.push_back(exit_offsets(in.direction, in.diameter, sc.spacing, sc.dimension));
    particle_mass_.push_back(sc.materials[in.material].density * volume);
  }
  report_.emitted_mass.assign(sc.inlets.size(), 0.0);
  report_.removed_mass.assign(sc.outlets.size(), 0.0);
}

namespace {
// The inlet's speed at time t: the constant, or the table (linear between
// rows, held beyond its ends).
double speed_at(const InletSpec& in, double t) {
  const auto& tab = in.speed_table;
  if (tab.empty()) return in.speed;
  if (t <= tab.front()[0]) return tab.front()[1];
  if (t >= tab.back()[0]) return tab.back()[1];
  const auto hi =
      std::upper_bound(tab.begin(), tab.end(), t, [](double x, const auto& row) { return x < row[0]; });
  const auto lo = hi - 1;
  const double w = (t - (*lo)[0]) / ((*hi)[0] - (*lo)[0]);
  return (*lo)[1] + w * ((*hi)[1] - (*lo)[1]);
}

// The integral of the speed over [a, b]: exact, the speed being linear
// between the table's rows (trapezoids split at the rows).
double speed_integral(const InletSpec& in, double a, double b) {
  if (in.speed_table.empty()) return in.speed * (b - a);
  double sum = 0.0, t = a;
  for (const auto& row : in.speed_table) {
    if (row[0] <= t) continue;
    if (row[0] >= b) break;
    sum += 0.5 * (row[0] - t) * (speed_at(in, t) + row[1]);
    t = row[0];
  }
  return sum + 0.5 * (b - t) * (speed_at(in, t) + speed_at(in, b));
}
}  // namespace

void Inflow::start(SimulationState& s, std::size_t setup_size) const {
  s.next_id = static_cast<std::uint32_t>(setup_size);
  s.inlets.assign(sc_.inlets.size(), InletState{});
  s.outlets.assign(sc_.outlets.size(), OutletState{});
}

double Inflow::emitted_length(std::size_t k, double t0, double t1) const {
  const InletSpec& in = sc_.inlets[k];
  const double a = std::max(t0, in.start_time), b = std::min(t1, in.end_time);
  if (!(b > a)) return 0.0;
  // Open over the whole step: exactly speed * dt, the displacement that
  // advance_fluid gives a particle moving at the speed.
  if (in.speed_table.empty() && a == t0 && b == t1) return in.speed * (t1 - t0);
  return speed_integral(in, a, b);
}

void Inflow::begin_step(const ParticleSet& ps, double t, double dt) {
  step_t0_ = t;
  step_dt_ = dt;
  const std::size_t n_in = sc_.inlets.size();
  step_velocity_.assign(n_in, Vec3{0, 0, 0});
  step_displacement_.assign(n_in, Vec3{0, 0, 0});
  for (std::size_t k = 0; k < n_in; ++k) {
    const InletSpec& in = sc_.inlets[k];
    const double length = emitted_length(k, t, t + dt);
    // Constant and open over the whole step: the speed itself; otherwise
    // the step's mean, so the held particles move by the emitted length.
    const bool constant = in.speed_table.empty() && in.start_time <= t && t + dt <= in.end_time;
    const double speed = constant ? in.speed : (dt > 0 ? length / dt : 0.0);
    step_velocity_[k] = speed * in.direction;
    step_displacement_[k] = dt * step_velocity_[k];
  }
  held_.clear();
  held_start_.clear();
  if (n_in == 0) return;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.inlet_buffer[i] != 0) {
      held_.push_back(i);
      held_start_.push_back(ps.position(i));
    }
}

void Inflow::hold_velocities(ParticleSet& ps) const {
  for (std::size_t i : held_) {
    const Vec3& u = step_velocity_[ps.inlet_buffer[i] - 1u];
    ps.vx[i] = u[0];
    ps.vy[i] = u[1];
    ps.vz[i] = u[2];
  }
}

void Inflow::hold_positions(ParticleSet& ps) const {
  hold_velocities(ps);
  const bool three_d = sc_.dimension == 3;
  for (std::size_t h = 0; h < held_.size(); ++h) {
    const std::size_t i = held_[h];
    const Vec3& d = step_displacement_[ps.inlet_buffer[i] - 1u];
    ps.x[i] = held_start_[h][0] + d[0];
    ps.y[i] = held_start_[h][1] + d[1];
    if (three_d) ps.z[i] = held_start_[h][2] + d[2];
  }
}

void Inflow::release(SimulationState& s) const {
  ParticleSet& ps = s.particles;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.inlet_buffer[i] == 0) continue;
    const InletSpec& in = sc_.inlets[ps.inlet_buffer[i] - 1u];
    const double downstream = dot(ps.position(i) - in.center, in.direction);
    if (downstream >= in.buffer_length || s.time >= in.end_time) ps.inlet_buffer[i] = 0;
  }
}

void Inflow::remove_outflow(SimulationState& s) {
  std::fill(report_.removed_mass.begin(), report_.removed_mass.end(), 0.0);
  if (sc_.outlets.empty()) return;
  ParticleSet& ps = s.particles;
  const double volume = std::pow(sc_.spacing, sc_.dimension);
  std::vector<unsigned char> remove(ps.size(), 0);
  std::size_t removed = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] != ParticleRole::Fluid) continue;
    const Vec3 p = ps.position(i);
    for (std::size_t o = 0; o < sc_.outlets.size(); ++o) {
      const OutletSpec& out = sc_.outlets[o];
      bool inside = true;
      for (int a = 0; a < sc_.dimension; ++a) inside = inside && p[a] >= out.min[a] && p[a] < out.max[a];
      if (!inside) continue;
      const double mass = sc_.materials[ps.material[i]].density * volume;
      report_.removed_mass[o] += mass;
      s.outlets[o].mass += mass;
      ++s.outlets[o].particles;
      remove[i] = 1;
      ++removed;
      break;  // the first outlet that holds it takes it
    }
  }
  if (removed > 0) ps.erase_flagged(remove);
}

void Inflow::emit(SimulationState& s) {
  ParticleSet& ps = s.particles;
  for (std::size_t k = 0; k < sc_.inlets.size(); ++k) {
    const InletSpec& in = sc_.inlets[k];
    InletState& st = s.inlets[k];
    report_.emitted_mass[k] = 0.0;
    st.emitted_length += emitted_length(k, step_t0_, s.time);
    const bool open = s.time < in.end_time;
    const Vec3 velocity = open ? speed_at(in, s.time) * in.direction : Vec3{0, 0, 0};
    const auto body = static_cast<std::uint16_t>(sc_.bodies.size() + k);
    const auto material = static_cast<std::uint16_t>(in.material);
    while ((static_cast<double>(st.layers) + 0.5) * sc_.spacing <= st.emitted_length) {
      // This layer's centre crossed the exit (emitted_length - s) ago.
      const double downstream = st.emitted_length - (static_cast<double>(st.layers) + 0.5) * sc_.spacing;
      const bool held = open && downstream < in.buffer_length;
      if (exits_[k].size() > std::numeric_limits<std::uint32_t>::max() - s.next_id)
        throw RuntimeFailure(
            fmt::format("step {}, t = {:.6g} s: inlet '{}': the particle ids are exhausted ({} "
                        "particles made so far; ids are 32-bit and never reused)",
                        s.step, s.time, in.name, s.next_id));
      for (const Vec3& q : exits_[k]) {
        const std::size_t i =
            ps.add(in.center + q + downstream * in.direction, ParticleRole::Fluid, material, body);
        ps.id[i] = s.next_id++;
        ps.vx[i] = velocity[0];
        ps.vy[i] = velocity[1];
        ps.vz[i] = velocity[2];
        ps.inlet_buffer[i] = held ? static_cast<std::uint16_t>(k + 1) : 0;
      }
      ++st.layers;
      st.particles += exits_[k].size();
      const double mass = particle_mass_[k] * static_cast<double>(exits_[k].size());
      st.mass += mass;
      report_.emitted_mass[k] += mass;
    }
  }
}

const FlowReport& Inflow::end_step(SimulationState& s) {
  if (empty()) return report_;
  release(s);
  remove_outflow(s);
  emit(s);
  return report_;
}

}  // namespace mpsoil
