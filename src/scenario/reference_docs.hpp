#pragma once
#include <string>

#include "params/param_spec.hpp"

namespace mpsoil {
// The scenario-file reference (docs/scenario.md), generated from the
// parameter declarations so that it can never disagree with the loader.
std::string scenario_reference_markdown();
// Appends the reference table (key, type, default, allowed, meaning) of one
// parameter table, for front ends that document their own sections.
void schema_table_markdown(std::string& md, const params::Schema& schema);
}  // namespace mpsoil
