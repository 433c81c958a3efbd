#include "scenario/overrides.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sstream>

#include "core/error.hpp"
#include "params/closest.hpp"

namespace mpsoil {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

// The override's value as a TOML node: TOML syntax when it parses ("2",
// "[0, 1]", "true", "\"x\""), else the raw text as a string ("2 s"). Both
// are parsed with the override as their origin, so messages name it.
toml::table parse_value_table(const std::string& origin, const std::string& value) {
  try {
    return toml::parse(fmt::format("v = {}", value), origin);
  } catch (const toml::parse_error&) {
    std::ostringstream quoted;
    quoted << toml::value<std::string>(value);
    return toml::parse(fmt::format("v = {}", quoted.str()), origin);
  }
}

}  // namespace

void apply_overrides(toml::table& root, const std::vector<std::string>& overrides) {
  for (const auto& ov : overrides) {
    const std::string origin = fmt::format("--set {}", ov);
    const auto eq = ov.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(fmt::format("{}: expected path=value, e.g. --set simulation.end_time=2s", origin));
    const std::string path = ov.substr(0, eq);
    const std::string value = ov.substr(eq + 1);
    std::vector<std::string> parts = split(path, '.');
    for (const auto& p : parts)
      if (p.empty()) throw InputError(fmt::format("{}: the path '{}' has an empty part", origin, path));
    if (parts.size() < 2)
      throw InputError(fmt::format("{}: the path must name a section and a key, e.g. simulation.end_time", origin));

    toml::table* target = &root;
    std::size_t i = 0;
    if (parts[0] == "bodies" || parts[0] == "inlets" || parts[0] == "outlets") {
      // Array-of-tables sections: an element is addressed by its name.
      const std::string& array = parts[0];
      const std::string kind = array == "bodies" ? "body" : array.substr(0, array.size() - 1);
      if (parts.size() != 3)
        throw InputError(fmt::format("{}: {} overrides are {}.<name>.<key>", origin, kind, array));
      toml::array* arr = root.get_as<toml::array>(array);
      std::vector<std::string> names;
      target = nullptr;
      if (arr) {
        for (auto& n : *arr) {
          auto* t = n.as_table();
          if (!t) continue;
          const auto name = (*t)["name"].value<std::string>();
          if (name) names.push_back(*name);
          if (name && *name == parts[1]) target = t;
        }
      }
      if (!target)
        throw InputError(fmt::format("{}: no {} named '{}'{}; {}: {}", origin, kind, parts[1],
                                     params::did_you_mean(parts[1], names), array, fmt::join(names, ", ")));
      i = 2;
    }
    for (; i + 1 < parts.size(); ++i) {
      toml::node* n = target->get(parts[i]);
      if (!n) {
        target->insert(parts[i], toml::table{});
        n = target->get(parts[i]);
      }
      if (!n->is_table()) throw InputError(fmt::format("{}: '{}' is not a table", origin, parts[i]));
      target = n->as_table();
    }
    toml::table parsed = parse_value_table(origin, value);
    toml::node* v = parsed.get("v");
    target->insert_or_assign(parts.back(), std::move(*v));
  }
}

}  // namespace mpsoil
