#pragma once
// Inlets and outlets (scenario [[inlets]], [[outlets]]): the only places
// where a run makes or removes particles.
//
// An inlet emits layers of fluid particles on a lattice of spacing l0
// across its exit (geometry/nozzle.hpp). Layer k holds the fluid that left
// the exit while the emitted length L = integral of the speed over time
// went from k l0 to (k + 1) l0; it appears when its centre reaches the exit,
// at L = (k + 1/2) l0, so the emitted count follows L without drift or bias.
// A new particle takes the next free id (SimulationState::next_id).
//
// Why a buffer: a particle that has just appeared has no fluid behind it,
// and the pressure of the flow in front would push it back into the nozzle.
// So emitted particles are held, through the ParticleSet::inlet_buffer
// flag, at the inlet velocity until they are buffer_length downstream:
// after the predictor their velocity is reset to the inlet's (the pressure
// is then solved with them moving at it), and at the end of the step their
// velocity and position are set to the prescribed motion whatever the
// correction, collision and shifting did. They take part in the pressure
// solve as fluid, so the free fluid in front sees a full neighbourhood
// behind it (the default buffer length is the largest influence radius)
// and the pressure at the exit is whatever the flow needs. A flag, not a
// region: fluid that flows back towards the nozzle is never grabbed and
// moved, and a held particle leaves the buffer exactly once.
//
// An outlet removes, at the end of every step, the fluid particles inside
// its box. Removal keeps the ids of the others (no renumbering).
#include <cstdint>
#include <vector>

#include "core/vec.hpp"
#include "scenario/scenario.hpp"
#include "state/simulation_state.hpp"

namespace mpsoil {

// What the inlets emitted and the outlets removed in one step.
struct FlowReport {
  std::vector<double> emitted_mass;  // per inlet [kg; kg/m in 2-D]
  std::vector<double> removed_mass;  // per outlet
};

class Inflow {
 public:
  explicit Inflow(const Scenario& sc);

  bool empty() const { return sc_.inlets.empty() && sc_.outlets.empty(); }
  // Per inlet: the particles of one layer, and the mass of a particle [kg;
  // kg/m in 2-D], so a layer is layer_size(k) * particle_mass(k).
  std::size_t layer_size(std::size_t inlet) const { return exits_[inlet].size(); }
  double particle_mass(std::size_t inlet) const { return particle_mass_[inlet]; }

  // A fresh run: the tallies at zero and the first new id after the
  // set-up's particles (ids 0..setup_size-1).
  void start(SimulationState& s, std::size_t setup_size) const;

  // Before the physics of a step from t over dt: how far each inlet moves
  // its held particles, and where they start.
  void begin_step(const ParticleSet& ps, double t, double dt);
  // After the predictor: the held particles move at their inlet's velocity.
  void hold_velocities(ParticleSet& ps) const;
  // After the correction: the held particles' velocity and position are the
  // prescribed ones.
  void hold_positions(ParticleSet& ps) const;
  // At the end of the step (time already advanced to s.time): releases the
  // held particles past their buffer, removes what lies in the outlets and
  // emits the layers that have reached the exit. Particle indices change.
  const FlowReport& end_step(SimulationState& s);
  const FlowReport& last_report() const { return report_; }

 private:
  // Length emitted by inlet k over [t0, t1] [m], and its velocity then.
  double emitted_length(std::size_t k, double t0, double t1) const;
  void release(SimulationState& s) const;
  void remove_outflow(SimulationState& s);
  void emit(SimulationState& s);

  const Scenario& sc_;
  std::vector<std::vector<Vec3>> exits_;  // per inlet: the layer's points relative to the exit centre
  std::vector<double> particle_mass_;
  // Within a step: the held particles, where they started, and per inlet
  // the velocity and displacement of the step.
  std::vector<std::size_t> held_;
  std::vector<Vec3> held_start_;
  std::vector<Vec3> step_velocity_, step_displacement_;
  double step_t0_ = 0.0, step_dt_ = 0.0;
  FlowReport report_;
};

}  // namespace mpsoil
