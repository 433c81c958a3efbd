#pragma once
// Sizes before allocations: a run that would not fit is refused before the
// first particle is made. The particle counts are estimated from the
// geometry (volumes, wall shells, what the inlets emit by the end time), the
// memory from the same model that `mpsoil check` prints (app/memory_estimate)
// and the frames on disk from their exact size per particle; the limits are
// the memory this process may still take (the least of MemAvailable, the
// cgroup's memory.max and the address-space and data ulimits) and the free
// space of the output folder's file system.
#include <filesystem>
#include <string>

#include "app/memory_estimate.hpp"
#include "scenario/scenario.hpp"

namespace mpsoil::app {

// Particles of every body and inlet, from the geometry alone (no lattice is
// walked: a box of 1e9 points costs nothing to estimate).
ParticleCounts estimate_particle_counts(const Scenario& sc);
// Of those, what the inlets emit by the end time (outlets not subtracted:
// the estimate is of the most there can be).
double inlet_particles(const Scenario& sc);

struct MemoryLimit {
  double bytes = 0;    // what may still be allocated
  std::string source;  // "MemAvailable", "cgroup memory.max", "ulimit -v", ...
};
MemoryLimit available_memory();

struct ResourceCheckOptions {
  bool allow_large = false;       // --allow-large: warn instead of refusing
  std::string spacing_key;        // the knob to name: "simulation.particle_spacing" or "uct.particle_spacing"
  std::filesystem::path out_dir;  // where the frames go; empty: no disk check
};

// Throws InputError (exit 2) with the estimate, the limit and the knob to
// turn when the run would not fit in memory or its frames not on disk;
// with allow_large it prints a warning instead.
void check_resources(const Scenario& sc, const ResourceCheckOptions& options);

}  // namespace mpsoil::app
