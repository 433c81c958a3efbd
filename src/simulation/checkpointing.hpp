#pragma once
// When a run writes checkpoints, and what makes a checkpoint belong to a
// scenario.
#include <cstdint>
#include <string>

#include "scenario/scenario.hpp"
#include "state/checkpoint.hpp"

namespace mpsoil {

struct CheckpointPolicy {
  std::uint64_t every_steps = 0;  // 0: not by step count
  double every_seconds = 600.0;   // wall-clock time between checkpoints; 0: not by time
  int keep = 2;                   // checkpoints kept on disk (the newest)
  CheckpointIdentity identity;    // written into every checkpoint
};

// The resolved scenario as JSON text, without what may change between a
// run and its resumption without changing a result: the thread count
// (results are bitwise independent of it, tests/cli/determinism.sh).
std::string scenario_fingerprint(const Scenario& sc);

// Throws InputError listing what differs when `now` is not the scenario
// the checkpoint at `source` was written for.
void refuse_changed_scenario(const std::string& checkpoint_fingerprint, const std::string& now,
                             const std::string& source);

}  // namespace mpsoil
