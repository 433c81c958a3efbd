#include "app/load_input.hpp"

#include "lab/uct/uct_spec.hpp"
#include "scenario/loader.hpp"

namespace mpsoil::app {

Scenario load_input(const ScenarioInput& input) {
  // A UCT file generates its bodies; what `check` shows is that scenario.
  if (input.path && is_uct_file(*input.path)) return uct::load_uct(input.path, input.overrides).scenario;
  if (input.path) return load_scenario_file(*input.path, input.overrides);
  Scenario sc = load_scenario_text(default_scenario_toml(), std::string(kDefaultScenarioName) + ".toml", input.overrides);
  sc.name = kDefaultScenarioName;
  return sc;
}

}  // namespace mpsoil::app
