#pragma once
#include "app/commands.hpp"
#include "scenario/scenario.hpp"

namespace mpsoil::app {
// The scenario named on the command line, or the built-in default case.
Scenario load_input(const ScenarioInput& input);
}  // namespace mpsoil::app
