#pragma once
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace mpsoil {

// Applies "--set path=value" overrides to a parsed TOML document before it
// is validated, so overridden values go through exactly the same checks as
// values in the file. Paths are dotted: "section.key",
// "materials.NAME.key", "bodies.NAME.key" (a body is found by its name).
void apply_overrides(toml::table& root, const std::vector<std::string>& overrides);

}  // namespace mpsoil
