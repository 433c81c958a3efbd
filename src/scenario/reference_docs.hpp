#pragma once
#include <string>

namespace mpsoil {
// The scenario-file reference (docs/scenario.md), generated from the
// parameter declarations so that it can never disagree with the loader.
std::string scenario_reference_markdown();
}  // namespace mpsoil
