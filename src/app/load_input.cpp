#include "app/load_input.hpp"

#include "scenario/loader.hpp"

namespace mpsoil::app {

Scenario load_input(const ScenarioInput& input) {
  if (input.path) return load_scenario_file(*input.path, input.overrides);
  Scenario sc = load_scenario_text(default_scenario_toml(), std::string(kDefaultScenarioName) + ".toml", input.overrides);
  sc.name = kDefaultScenarioName;
  return sc;
}

}  // namespace mpsoil::app
