#pragma once
// Loads a scenario from TOML: applies --set overrides, validates every key
// against the declarations in scenario/schema.hpp and resolves defaults.
// Any problem is an InputError naming file, line, key, value and what is
// allowed.
#include <filesystem>
#include <string>
#include <toml++/toml.h>
#include <string_view>
#include <vector>

#include "scenario/scenario.hpp"

namespace mpsoil {

// `overrides` are "path=value" strings from --set, e.g.
// "simulation.end_time=2 s", "materials.water.viscosity=2e-3",
// "bodies.column.max=[0.2, 0.4]". A value that is not valid TOML is taken
// as a string, so units need no quoting on the command line.
Scenario load_scenario_file(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
// The steps of load_scenario_text, for front ends that build part of the
// document themselves (the UCT generates its bodies): parse (TOML errors
// become InputErrors with file:line), then validate a parsed document.
toml::table parse_scenario_toml(std::string_view text, const std::string& source_name);
Scenario load_scenario_table(const toml::table& root, std::string_view text, const std::string& source_name);

Scenario load_scenario_text(std::string_view text, const std::string& source_name,
                            const std::vector<std::string>& overrides = {});

}  // namespace mpsoil
