#pragma once
#include <cstddef>
#include <filesystem>

#include "scenario/scenario.hpp"

namespace mpsoil::app {

struct MemoryEstimate {
  double particles = 0, neighbor_list = 0, grid = 0;  // bytes
  double total_bytes() const { return particles + neighbor_list + grid; }
};

// What a run of `n_particles` will hold in its main arrays, from the lattice
// neighbour count at the largest radius.
MemoryEstimate estimate_memory(const Scenario& sc, std::size_t n_particles);

// Makes sure `dir` can take a new run's results. An existing folder that
// holds mpsoil results is refused unless `force`; with `force` only the
// files mpsoil writes are removed, nothing else in the folder.
void prepare_output_dir(const std::filesystem::path& dir, bool force);

// The OpenMP threads of a run: `cli_threads` (--threads) if set, else the
// scenario's `threads`, else every core; then placed (place_threads).
void set_up_threads(int cli_threads, int scenario_threads);

}  // namespace mpsoil::app
