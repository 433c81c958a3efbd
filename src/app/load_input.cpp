#include "app/load_input.hpp"

#include <cstdio>

#include "lab/uct/uct_spec.hpp"
#include "scenario/loader.hpp"

namespace mpsoil::app {

Scenario load_input(const ScenarioInput& input) {
  // A UCT file generates its bodies; what `check` shows is that scenario.
  if (input.path && is_uct_file(*input.path)) return uct::load_uct(input.path, input.overrides).scenario;
  if (input.path) return load_scenario_file(*input.path, input.overrides);
  throw InputError("no scenario file given (the built-in default case is the UCT: mpsoil uct)");
}

void print_warnings(const Scenario& sc) {
  for (const std::string& w : sc.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

}  // namespace mpsoil::app
