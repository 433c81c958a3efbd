#pragma once
// What differs between two JSON documents, one line per differing leaf
// ("solver.scheme: was \"classic\", now \"consistent\""), for messages that
// refuse to continue a run or a study whose input changed.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mpsoil {

// Objects are compared key by key (dotted paths); arrays and scalars as a
// whole. A text of several lines is reported by its first differing line.
std::vector<std::string> json_differences(const nlohmann::json& was, const nlohmann::json& now);

}  // namespace mpsoil
