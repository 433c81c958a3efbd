#pragma once
// The [[inlets]] and [[outlets]] arrays of a scenario: parsed against their
// declarations (scenario/schema.hpp) and checked against the rest of the
// scenario (materials, domain, particle spacing, scheme). Needs the domain
// resolved first.
#include <toml++/toml.h>

#include <string>

#include "scenario/scenario.hpp"

namespace mpsoil {

void load_inlets_and_outlets(const toml::table& root, Scenario& sc, const std::string& source_name);

}  // namespace mpsoil
