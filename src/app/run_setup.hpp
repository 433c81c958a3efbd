#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

#include "scenario/scenario.hpp"

namespace mpsoil::app {

// The key that sets the particle spacing of `sc`: the knob a refusal names.
std::string spacing_key(const Scenario& sc);

// The OpenMP threads of a run: `cli_threads` (--threads) if set, else the
// scenario's `threads`, else every core; then placed (place_threads).
void set_up_threads(int cli_threads, int scenario_threads);

}  // namespace mpsoil::app
