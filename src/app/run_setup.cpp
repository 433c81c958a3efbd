#include "app/run_setup.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <system_error>

#include "core/error.hpp"
#include "core/thread_placement.hpp"
#include "mps/lattice.hpp"

namespace mpsoil::app {

namespace fs = std::filesystem;

MemoryEstimate estimate_memory(const Scenario& sc, std::size_t n) {
  const double r_max = std::max(sc.radius_number_density, sc.radius_laplacian);
  const LatticeConstants lc = lattice_constants(sc.dimension, sc.spacing, r_max);
  MemoryEstimate m;
  const double per_particle_fields = 8 * sizeof(double) + sizeof(std::uint32_t) + 2 * sizeof(std::uint16_t) + 1;
  m.particles = per_particle_fields * double(n);
  m.neighbor_list = (double(lc.neighbours) * sizeof(std::uint32_t) + sizeof(std::uint64_t)) * double(n);
  m.grid = 3.0 * sizeof(std::uint32_t) * double(n);  // sort order, cell of particle, cell starts (about one per particle)
  return m;
}

namespace {
// Names of what a run writes; only these are removed by --force.
bool is_run_output(const fs::path& p) {
  const std::string name = p.filename().string();
  const std::string ext = p.extension().string();
  return name == "frames" || name == "checkpoints" || name == "run.json" || ext == ".pvd" || ext == ".csv" ||
         name == "summary.json" || name == "stress_strain.svg" || name == "fault_particles.vtu";
}
}  // namespace

void prepare_output_dir(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError(fmt::format("output path {} exists and is not a folder", dir.string()));
    bool has_results = false;
    for (const auto& e : fs::directory_iterator(dir, ec)) has_results = has_results || is_run_output(e.path());
    if (has_results && !force)
      throw InputError(fmt::format("output folder {} already holds results; pass --force to overwrite them, "
                                   "or choose another folder with --out",
                                   dir.string()));
    if (has_results) {
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (is_run_output(e.path())) fs::remove_all(e.path(), ec);
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure(fmt::format("cannot create the output folder {}: {}", dir.string(), ec.message()));
}

void set_up_threads(int cli_threads, int scenario_threads) {
  const int threads = cli_threads > 0 ? cli_threads : scenario_threads;
  if (threads > 0) omp_set_num_threads(threads);
  place_threads();
}

}  // namespace mpsoil::app
