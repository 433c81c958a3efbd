#pragma once
// The time loop of the incompressible MPS solver: owns the state, the
// neighbour search and the solver scheme (solver/scheme.hpp) that advances
// it, chooses the step size, moves the bodies, runs the inlets and outlets,
// and writes frames, the CSV log and checkpoints. What happens inside a
// step is the scheme's; the loop offers it the services of StepContext.
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "neighbors/cell_grid.hpp"
#include "neighbors/neighbor_list.hpp"
#include "output/frame_writer.hpp"
#include "scenario/scenario.hpp"
#include "setup/particle_setup.hpp"
#include "simulation/checkpointing.hpp"
#include "simulation/inflow.hpp"
#include "simulation/progress.hpp"
#include "simulation/progress_hook.hpp"
#include "simulation/run_log.hpp"
#include "solver/free_surface.hpp"
#include "solver/mps_constants.hpp"
#include "solver/particle_properties.hpp"
#include "solver/scheme.hpp"
#include "solver/surface_tension.hpp"
#include "state/simulation_state.hpp"

namespace mpsoil {

// Completed: reached the end time; Stopped: an observer ended the run
// early; Interrupted: SIGINT/SIGTERM, after writing a checkpoint.
enum class RunStatus { Completed, Stopped, Interrupted };

// A fault that stops a run: a linear solve that failed, NaN, a particle
// outside the domain, a step below dt_min. The message names the step, the
// time, the cause and the particle ids involved.
class Simulation;

struct SimulationOptions {
  std::filesystem::path out_dir;  // empty: no output (tests)
  bool quiet = true;
  // Called after every step (and once before the first, at t = 0);
  // returning false ends the run with RunStatus::Stopped and a last frame.
  std::function<bool(const Simulation&)> observer;
  // Checkpoints into out_dir/checkpoints (needs out_dir); none: no
  // checkpoints, and a stop request still ends the run (Interrupted).
  std::optional<CheckpointPolicy> checkpoints;
  // The observer's own state for a checkpoint (it may also flush its files).
  std::function<void(CheckpointSections&)> checkpoint_sections;
  // Continue from this state (a checkpoint's) instead of the set-up: run()
  // then continues the frames and the log where the checkpoint left them,
  // without calling the observer for the state it starts from.
  const SimulationState* resume_from = nullptr;
  // Called after every step, after the progress line.
  ProgressHook progress_hook;
};

class Simulation final : private StepContext {
 public:
  Simulation(const Scenario& scenario, SimulationOptions options);
  // The simulation keeps a reference to its scenario: a temporary one
  // would be gone after the constructor.
  Simulation(Scenario&&, SimulationOptions) = delete;

  // Advances one step; throws NumericalFault.
  const StepReport& step();
  // Runs to the end time, writing frames and the log; returns Completed or
  // throws NumericalFault after writing a final frame.
  RunStatus run();

  // The state between steps, number densities included (computed here, on
  // first reading after a step: see refresh_number_density).
  const SimulationState& state() const {
    refresh_number_density();
    return state_;
  }
  SimulationState& state() {
    refresh_number_density();
    return state_;
  }
  const ParticleSetup& setup() const { return setup_; }
  const MpsConstants& constants() const { return consts_; }
  const NeighborList& neighbors() const { return nl_; }
  const ParticleProperties& properties() const { return props_; }
  const SolverScheme& scheme() const { return *scheme_; }
  // Free-surface flags of the state as it is now, in its particle order
  // (detected afresh: the pressure step's own flags belong to the positions
  // and order before the step's closing sort by cell).
  std::vector<std::uint8_t> free_surface() const;
  // Forces on the bodies at the current state (index = body index).
  std::vector<BodyForce> body_forces() const;
  const StepReport& last_report() const { return report_; }
  // What the inlets emitted and the outlets removed in the last step, and
  // the inlets' layer sizes and particle masses.
  const FlowReport& last_flow() const { return inflow_.last_report(); }
  const Inflow& inflow() const { return inflow_; }
  // Between two steps where a checkpoint resumes bit for bit (the scheme
  // carries nothing over that a checkpoint does not hold): checkpoints and
  // stop requests wait for one.
  bool at_resumable_step() const { return scheme_->at_resumable_step(); }
  // The last checkpoint written by this run (empty if none).
  const std::filesystem::path& last_checkpoint() const { return last_checkpoint_; }
  // The signal that interrupted run() (RunStatus::Interrupted), or 0.
  int interrupt_signal() const { return interrupt_signal_; }
  // Per particle: the flow state of its material at its shear rate
  // (Newtonian, rigid or fluid; walls Newtonian).
  FlowState flow_state(std::size_t i) const;

 private:
  // StepContext: what the scheme's step asks of the loop.
  SimulationState& step_state() override { return state_; }
  NeighborList& neighbor_list() override { return nl_; }
  ParticleProperties& particle_properties() override { return props_; }
  StepReport& report() override { return report_; }
  std::span<const double> start_velocity(int axis) const override;
  void apply_surface_tension(double dt, bool recompute) override;
  void move_particles(double dt) override;
  void hold_inlet_velocities() override;
  void rebuild_neighbors_in_place() override;
  void refresh_properties() override;
  void wrap_periodic() override;

  // Refuses a checkpoint's state that the scenario cannot continue.
  void check_resumable(const SimulationState& from) const;
  // A step needs the number densities at x* only, which it computes itself;
  // those at the positions it ends on are for whoever reads the state (the
  // frames, checkpoints, observers, tests). They are computed when first
  // read, from the list the step closed with (which is at those positions
  // until the next step moves the particles), instead of at every step: a
  // pass over every pair that nobody may read. A mid-step fault frame shows
  // the last densities computed. Logically const: it fills a cache of the
  // state's own values.
  void refresh_number_density() const;
  // Grid and list at the present positions. With sort, the particles are
  // re-sorted by cell and their properties recomputed; without, only the
  // wall densities are: for a list within a step, where no particle
  // changed order, material or shear rate since the sorted build.
  void rebuild_neighbors(bool sort);
  // The next step, and the longest step that the Courant limit and the
  // scheme's stability limit alone allow (infinite where neither binds).
  struct StepChoice {
    double dt;
    double stability_limit;
  };
  StepChoice choose_dt() const;
  // dt, or the capillary limit of surface tension where that is shorter.
  double capillary_limit(double dt) const;
  // After the scheme's step: the clock, inlets and outlets, the check, and
  // the neighbours at the new positions.
  void finish_step(double dt);
  void write_frame();
  // fault_particles.vtu in the output folder: the particles of a fault.
  void write_fault_particles(const std::vector<std::uint32_t>& ids) const;
  void save_checkpoint();
  bool checkpoint_due() const;
  void log_row(double wall_seconds);
  // Between two steps of run(): a stop request, a due checkpoint. Returns
  // true when the run was interrupted (a checkpoint was written).
  bool between_steps(Progress& progress, bool& stop_noted);

  const Scenario& sc_;
  SimulationOptions opt_;
  ParticleSetup setup_;
  SimulationState state_;
  MpsConstants consts_;
  Domain domain_;
  CellGrid grid_;
  NeighborList nl_;
  ParticleProperties props_;
  std::unique_ptr<SolverScheme> scheme_;
  FreeSurfaceSettings surface_detection_;  // of [pressure], for free_surface()
  SurfaceTension surface_tension_;
  // sigma per material while [surface_tension] is enabled, else empty.
  std::vector<double> sigma_;
  Inflow inflow_;
  StepReport report_;
  std::vector<double> u0x_, u0y_, u0z_;
  std::optional<FrameWriter> frames_;
  std::optional<RunLog> log_;
  bool resumed_ = false;
  mutable bool number_density_stale_ = false;
  std::filesystem::path last_checkpoint_;
  std::uint64_t checkpoint_step_ = 0;
  std::chrono::steady_clock::time_point checkpoint_clock_;
  int interrupt_signal_ = 0;
};

}  // namespace mpsoil
