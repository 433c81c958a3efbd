// `mpsoil run`: set up a scenario, compute its MPS fields and write the
// results. Until the incompressible solver lands (issue 3) a run stops after
// the initial state: particles, neighbour search, number density, the first
// frame, the time-series log and run.json.
#include <fmt/format.h>
#include <omp.h>

#include <chrono>

#include "app/commands.hpp"
#include "app/load_input.hpp"
#include "app/run_setup.hpp"
#include "mps/lattice.hpp"
#include "mps/operators.hpp"
#include "neighbors/cell_grid.hpp"
#include "neighbors/neighbor_list.hpp"
#include "output/csv_writer.hpp"
#include "output/frame_writer.hpp"
#include "output/run_info.hpp"
#include "setup/particle_setup.hpp"
#include "state/simulation_state.hpp"

namespace mpsoil::app {

namespace fs = std::filesystem;

int run_command(const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Scenario sc = load_input(opt.input);
  const fs::path out = opt.out_dir ? *opt.out_dir : fs::path("out") / sc.name;
  prepare_output_dir(out, opt.force);
  const int threads = opt.threads > 0 ? opt.threads : sc.threads;
  if (threads > 0) omp_set_num_threads(threads);

  SimulationState state(sc.dimension);
  ParticleSetup setup = build_particles(sc);
  state.particles = std::move(setup.particles);
  ParticleSet& ps = state.particles;

  nlohmann::json info = make_run_info(sc.source_text, sc.source_path.string(), sc.resolved_json());
  for (const auto& b : setup.bodies)
    info["particles"][b.name] = {{"fluid", b.fluid}, {"wall", b.wall}, {"dummy", b.dummy}};
  info["particles_total"] = ps.size();
  write_run_json(out, info);

  // Neighbour search at the largest radius; the list serves every operator.
  const double r_max = std::max(sc.radius_number_density, sc.radius_laplacian);
  CellGrid grid;
  grid.build(ps, r_max);
  NeighborList neighbors;
  neighbors.build(ps, grid, r_max);
  number_density(ps, neighbors, sc.radius_number_density, ps.number_density);
  const LatticeConstants nd = lattice_constants(sc.dimension, sc.spacing, sc.radius_number_density);

  FrameWriter frames(out);
  frames.write(ps, state.time);
  state.frames_written = frames.frame_count();

  CsvWriter log(out / "log.csv", {{"time", "s"},
                                  {"step", "-"},
                                  {"dt", "s"},
                                  {"particles", "-"},
                                  {"fluid_particles", "-"},
                                  {"mean_fluid_number_density_ratio", "-"},
                                  {"wall_time", "s"}});
  double sum = 0.0;
  std::size_t nf = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.role[i] == ParticleRole::Fluid) {
      sum += ps.number_density[i] / nd.n0;
      ++nf;
    }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  log.row({state.time, double(state.step), state.dt, double(ps.size()), double(nf), nf ? sum / double(nf) : 0.0, elapsed});

  if (!opt.quiet) {
    fmt::print("mpsoil: {} ({}-D), {} particles ({} fluid), written to {}\n", sc.name, sc.dimension, ps.size(), nf,
               out.string());
    fmt::print("  initial state only: time integration arrives with the incompressible solver\n");
  }
  return kExitSuccess;
}

}  // namespace mpsoil::app
