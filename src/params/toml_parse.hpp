#pragma once
// Reads one TOML table against a Schema: rejects unknown keys (naming the
// closest valid one), checks types, units and ranges, and fills defaults.
#include <functional>
#include <string>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "params/param_values.hpp"

namespace mpsoil::params {

struct ParseContext {
  int dimension = 3;   // how many components a Vector has
  std::string label;   // how the table is named in messages: "[simulation]", "body 'plate'"
  // Extra explanation for an unknown key, e.g. "'radius' belongs to shape
  // 'cylinder'"; may return "".
  std::function<std::string(std::string_view key)> unknown_key_hint;
};

// Where a TOML node came from. Nodes made from a --set override carry the
// override text as their "file" and no line.
SourceLocation location_of(const toml::source_region& src);

ParamValues parse_table(const toml::table& table, const Schema& schema, const ParseContext& ctx);

// Converts one TOML node to a value of `spec` (unit conversion, type and
// range checks); throws InputError naming the key, the value and what is
// allowed.
Value parse_value(const toml::node& node, const ParamSpec& spec, const ParseContext& ctx);

}  // namespace mpsoil::params
