#pragma once
#include "app/commands.hpp"
#include "scenario/scenario.hpp"

namespace mpsoil::app {
// The scenario named on the command line (a plain scenario or a UCT file).
Scenario load_input(const ScenarioInput& input);
// Says the scenario's warnings on stderr ("warning: ...").
void print_warnings(const Scenario& sc);
}  // namespace mpsoil::app
