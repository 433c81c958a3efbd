#pragma once
// A solver scheme: one formulation of the time step (theory §4), a component
// chosen by name in [solver] scheme, in the style of the material models
// (models/material_model.hpp). Each scheme lives in its own folder
// (solver/classic/, solver/consistent/), declares the scenario sections of
// its settings and reads them itself; the time loop
// (simulation/simulation.hpp) knows schemes only through this interface.
// docs/ARCHITECTURE.md lists the files a new scheme adds.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec.hpp"
#include "geometry/body_spec.hpp"
#include "models/material_spec.hpp"
#include "neighbors/domain.hpp"
#include "neighbors/neighbor_list.hpp"
#include "params/param_values.hpp"
#include "solver/body_force.hpp"
#include "solver/mps_constants.hpp"
#include "solver/particle_properties.hpp"
#include "solver/step_report.hpp"
#include "state/simulation_state.hpp"

namespace mpsoil {

// What a scheme is made from: the problem as the loop set it up and the
// scenario's parsed sections, from which it reads its own settings.
struct SchemeSetup {
  int dimension = 3;
  Vec3 gravity{};
  MpsConstants constants;
  Domain domain;
  std::span<const MaterialSpec> materials;
  std::span<const BodySpec> bodies;
  // The particles as set up (fresh or resumed alike): what is fixed to a
  // wall particle by its id (wall surfaces, patches) comes from them.
  const ParticleSet* initial_particles = nullptr;
  const params::Sections* sections = nullptr;
};

// The time loop's side of a step: the state and the services a scheme's
// step calls at the points its formulation needs them.
class StepContext {
 public:
  virtual ~StepContext() = default;
  // The state as the step leaves it (number densities as the step computed them).
  virtual SimulationState& step_state() = 0;
  virtual NeighborList& neighbor_list() = 0;
  virtual ParticleProperties& particle_properties() = 0;
  virtual StepReport& report() = 0;
  // The fluid velocities at the start of the step, by particle.
  virtual std::span<const double> start_velocity(int axis) const = 0;
  // Surface tension on the current positions, as dt a added to the fluid
  // velocities (a body force in both schemes); `recompute` false adds the
  // force last computed again (a repeated solve of the same step).
  virtual void apply_surface_tension(double dt, bool recompute = true) = 0;
  // x += dt u for the fluid (inlet-held particles at the inlet velocity),
  // walls along their prescribed motion, periodic axes wrapped.
  virtual void move_particles(double dt) = 0;
  // The particles held in an inlet's buffer at the inlet's velocity of the
  // step (simulation/inflow.hpp); move_particles does it too.
  virtual void hold_inlet_velocities() = 0;
  // The neighbour list at the present positions without re-sorting, so
  // that particle indices stay valid within the step, and the number
  // densities on it.
  virtual void rebuild_neighbors_in_place() = 0;
  // Densities and viscosities from the materials at the current shear rates.
  virtual void refresh_properties() = 0;
  // Positions on periodic axes back into the domain.
  virtual void wrap_periodic() = 0;
};

class SolverScheme {
 public:
  virtual ~SolverScheme() = default;
  virtual std::string_view name() const = 0;
  // The longest step the scheme's explicit parts allow at this state
  // (infinity when they set no limit); `courant` of [time_step].
  virtual double stability_limit(const SimulationState& state, double courant) const = 0;
  // The step after the loop's limits: at most dt, shorter where the
  // scheme's own terms need it (the classic explicit viscosity).
  virtual double limit_step(double dt, const ParticleProperties& props) const = 0;
  // One step of size dt. `stability_limit`: what the loop's Courant limit
  // and this scheme's stability_limit allow. Throws NumericalFault.
  virtual void step(StepContext& ctx, double dt, double stability_limit) = 0;
  // After the loop has re-sorted the particles and rebuilt the neighbours
  // at the new positions.
  virtual void after_neighbor_rebuild(StepContext& ctx) = 0;
  // The forces of the fluid on the bodies at the current state.
  virtual std::vector<BodyForce> body_forces(const SimulationState& state, const NeighborList& nl,
                                             const ParticleProperties& props) const = 0;
  // Whether a checkpoint here resumes bit for bit (nothing is carried over
  // steps that a checkpoint does not hold); if not, `wait_note` says what
  // the loop waits for.
  virtual bool at_resumable_step() const = 0;
  virtual std::string wait_note() const { return {}; }
};

struct SchemeInfo {
  std::string name;
  std::string doc;
  // The scenario sections that hold its settings, in the order of the docs.
  std::vector<const params::Schema*> (*sections)();
  std::unique_ptr<SolverScheme> (*create)(const SchemeSetup&);
  // What the scheme supports; the loader refuses a scenario that needs
  // more, naming the scheme that has it.
  bool surface_tension = false;
  bool inflow = false;  // inlets and outlets
  // Materials whose stress has a memory (models/stress_memory.hpp).
  bool stress_memory = false;
};

// Every scheme compiled in; the order is the order of the docs.
std::span<const SchemeInfo> solver_schemes();
const SchemeInfo* find_solver_scheme(std::string_view name);
std::vector<std::string> solver_scheme_names();
// The schemes that have a feature, quoted, for messages: "\"classic\"".
std::string schemes_supporting(bool SchemeInfo::*feature);

// [pressure] on_failure: whether a run goes on past a linear solve that did
// not converge (both schemes).
bool continue_on_failure(const params::Sections& sections);

// The end of every unconverged-solve message: how to go on instead.
inline constexpr const char* kGoOnHint =
    "pressure.on_failure = \"continue\" lets a run go on past such a step";

}  // namespace mpsoil
