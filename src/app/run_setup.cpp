#include "app/run_setup.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <system_error>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/thread_placement.hpp"

namespace mpsoil::app {

std::vector<std::string> SafetyOptions::as_args() const {
  std::vector<std::string> args;
  if (allow_large) args.emplace_back("--allow-large");
  for (const std::string& l : input_limits) args.insert(args.end(), {"--input-limit", l});
  return args;
}

std::string spacing_key(const Scenario& sc) {
  const bool uct =
      std::any_of(sc.sections.begin(), sc.sections.end(), [](const auto& s) { return s.first == "uct"; });
  return uct ? "uct.particle_spacing" : "simulation.particle_spacing";
}

void set_up_threads(int cli_threads, int scenario_threads) {
  const int threads = cli_threads > 0 ? cli_threads : scenario_threads;
  if (threads > 0) omp_set_num_threads(threads);
  place_threads();
}

}  // namespace mpsoil::app
