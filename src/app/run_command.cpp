// `mpsoil run`: set up a scenario, run the incompressible MPS solver to the
// end time and write frames, the CSV log and run.json.
#include <fmt/format.h>
#include <omp.h>

#include "app/commands.hpp"
#include "app/load_input.hpp"
#include "app/run_setup.hpp"
#include "output/run_info.hpp"
#include "simulation/simulation.hpp"

namespace mpsoil::app {

namespace fs = std::filesystem;

int run_command(const RunOptions& opt) {
  const Scenario sc = load_input(opt.input);
  const fs::path out = opt.out_dir ? *opt.out_dir : fs::path("out") / sc.name;
  prepare_output_dir(out, opt.force);
  const int threads = opt.threads > 0 ? opt.threads : sc.threads;
  if (threads > 0) omp_set_num_threads(threads);

  if (!opt.quiet)
    for (const auto& b : sc.bodies)
      if (b.mesh)
        for (const auto& line : b.mesh->report()) fmt::print("mpsoil: body {}: {}\n", b.name, line);
  Simulation sim(sc, SimulationOptions{.out_dir = out, .quiet = opt.quiet});
  nlohmann::json info = make_run_info(sc.source_text, sc.source_path.string(), sc.resolved_json());
  for (const auto& b : sim.setup().bodies)
    info["particles"][b.name] = {{"fluid", b.fluid}, {"wall", b.wall}, {"dummy", b.dummy}};
  info["particles_total"] = sim.state().particles.size();
  write_run_json(out, info);
  if (!opt.quiet)
    fmt::print("mpsoil: {} ({}-D), {} particles ({} fluid) -> {}\n", sc.name, sc.dimension,
               sim.state().particles.size(), sim.state().particles.count(ParticleRole::Fluid), out.string());
  sim.run();
  return kExitSuccess;
}

}  // namespace mpsoil::app
