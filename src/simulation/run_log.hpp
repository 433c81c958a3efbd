#pragma once
// log.csv of a run: one row per step (and one at t = 0) with the step size,
// the solves, the forces on the walls, the inflow and outflow, and where
// the time went. docs/output.md lists the columns.
#include <filesystem>
#include <optional>
#include <vector>

#include "output/csv_writer.hpp"
#include "scenario/scenario.hpp"
#include "simulation/inflow.hpp"
#include "solver/body_force.hpp"
#include "solver/step_report.hpp"
#include "state/simulation_state.hpp"

namespace mpsoil {

class RunLog {
 public:
  // A new log in dir, or (resumed) the one a checkpoint counted
  // state.log_rows rows of, continued after them.
  RunLog(const Scenario& sc, const std::filesystem::path& dir, bool resumed, const SimulationState& state,
         bool surface_tension);

  // The row of the state after a step; forces: on every body.
  void row(const SimulationState& state, const StepReport& report, const FlowReport& flow,
           const std::vector<BodyForce>& forces, double wall_seconds);
  // The rows written so far on the disk (before a checkpoint counts them).
  void sync() { csv_->sync(); }

 private:
  const Scenario& sc_;
  bool surface_tension_ = false;
  std::optional<CsvWriter> csv_;
};

}  // namespace mpsoil
