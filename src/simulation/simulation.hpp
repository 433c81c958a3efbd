#pragma once
// The time loop of the incompressible MPS solver: owns the state, the
// neighbour search and the physics steps, and writes frames and the CSV log.
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "measure/body_forces.hpp"
#include "neighbors/cell_grid.hpp"
#include "neighbors/neighbor_list.hpp"
#include "output/csv_writer.hpp"
#include "output/frame_writer.hpp"
#include "scenario/scenario.hpp"
#include "setup/particle_setup.hpp"
#include "simulation/checkpointing.hpp"
#include "simulation/inflow.hpp"
#include "simulation/progress.hpp"
#include "solver/collision.hpp"
#include "solver/mps_constants.hpp"
#include "solver/particle_properties.hpp"
#include "solver/particle_shifting.hpp"
#include "solver/pressure_step.hpp"
#include "solver/stokes_step.hpp"
#include "solver/surface_tension.hpp"
#include "solver/viscosity_step.hpp"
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
};

class Simulation {
 public:
  Simulation(const Scenario& scenario, SimulationOptions options);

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
  // Between two steps where a checkpoint resumes bit for bit: the classic
  // pressure solve may carry its AMG hierarchy over steps, and a checkpoint
  // does not hold one, so checkpoints (and stop requests) wait for a step
  // whose solve sets up afresh, as the resumed run's first solve does.
  bool at_resumable_step() const;
  // The last checkpoint written by this run (empty if none).
  const std::filesystem::path& last_checkpoint() const { return last_checkpoint_; }
  // The signal that interrupted run() (RunStatus::Interrupted), or 0.
  int interrupt_signal() const { return interrupt_signal_; }
  // Per particle: the flow state of its material at its shear rate
  // (Newtonian, rigid or fluid; walls Newtonian).
  FlowState flow_state(std::size_t i) const;
  // The settings of the classic step's pressure solve, from the scenario.
  LinearSolveSettings pressure_solve_settings() const;

 private:
  // A step needs the number densities at x* only, which it computes itself;
  // those at the positions it ends on are for whoever reads the state (the
  // frames, checkpoints, observers, tests). They are computed when first
  // read, from the list the step closed with (which is at those positions
  // until the next step moves the particles), instead of at every step:
  // 1.7 % of a 2-D dam-break step that nobody reads. A mid-step fault frame
  // shows the last densities computed. Logically const: it fills a cache
  // of the state's own values.
  void refresh_number_density() const;
  // Grid and list at the present positions. With sort, the particles are
  // re-sorted by cell and their properties recomputed; without, only the
  // wall densities are: for the classic step's list at x*, where no
  // particle changed order, material or shear rate since the sorted build.
  void rebuild_neighbors(bool sort);
  // Whether the list keeps near rows (r_nd) beside the full ones: whenever
  // r_nd is inside the list's radius (they save more than they cost, see
  // rebuild_neighbors).
  bool keeps_near_rows() const;
  // Density and viscosity of every particle from its material (and shear
  // rate); walls take the density of the fluid beside them.
  void refresh_properties();
  void step_classic(double dt);
  void step_consistent(double dt);
  // Surface tension on the current positions, as dt a added to the fluid
  // velocities (both schemes take it as a body force).
  void apply_surface_tension(double dt);
  void update_shear_rates();
  std::vector<std::uint8_t> fixed_components() const;
  // The next step, and the longest step that the Courant and acceleration
  // limits alone allow (infinite where neither binds).
  struct StepChoice {
    double dt;
    double stability_limit;
  };
  StepChoice choose_dt() const;
  // The step dt_s of the pressure source's density term, rho/dt_s^2
  // (pressure.density_step_factor): the stability limit, no shorter than
  // dt and no longer than factor sqrt(l0 / a_p) (a_p: the pressure's last
  // largest acceleration), the viscous time of the least viscous particle
  // and pressure.density_step_ratio dt.
  double density_step(double dt, double stability_limit) const;
  bool use_implicit_viscosity(double dt_other) const;
  void advance_fluid(double dt);  // x += dt u for fluid particles
  void move_walls(double dt);
  void wrap_periodic();
  void check_state() const;
  void write_frame();
  // fault_particles.vtu in the output folder: the particles of a fault.
  void write_fault_particles(const std::vector<std::uint32_t>& ids) const;
  void open_log();
  void save_checkpoint();
  bool checkpoint_due() const;
  void log_row(double wall_seconds);

  const Scenario& sc_;
  SimulationOptions opt_;
  ParticleSetup setup_;
  SimulationState state_;
  MpsConstants consts_;
  Domain domain_;
  CellGrid grid_;
  NeighborList nl_;
  ParticleProperties props_;
  ViscosityStep viscosity_;
  PressureStep pressure_;
  CollisionStep collision_;
  StokesStep stokes_;
  std::optional<WallDistance> wall_distance_;
  GradientStencil shear_stencil_;  // classic scheme: for the shear rate of shear-dependent materials
  bool shear_dependent_ = false;
  std::vector<int> free_slip_axis_;  // per body: the normal axis of a free-slip plate (consistent), or -1
  std::vector<BodyForce> consistent_forces_;
  ParticleShifting shifting_;
  SurfaceTension surface_tension_;
  // sigma per material while [surface_tension] is enabled, else empty.
  std::vector<double> sigma_;
  Inflow inflow_;
  StepReport report_;
  std::vector<double> u0x_, u0y_, u0z_;
  std::vector<std::uint8_t> shifted_rows_;  // the rows shifting reads (classic step, 2-D)
  std::vector<Vec3> wall_patches_;  // by particle id, see measure/wall_patches.hpp
  std::optional<FrameWriter> frames_;
  std::optional<CsvWriter> log_;
  bool resumed_ = false;
  mutable bool number_density_stale_ = false;
  std::filesystem::path last_checkpoint_;
  std::uint64_t checkpoint_step_ = 0;
  std::chrono::steady_clock::time_point checkpoint_clock_;
  int interrupt_signal_ = 0;
};

}  // namespace mpsoil
