#include "params/toml_parse.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "core/printable.hpp"
#include "params/closest.hpp"

namespace mpsoil::params {

SourceLocation location_of(const toml::source_region& src) {
  SourceLocation where;
  if (src.path) where.file = *src.path;
  if (where.file.rfind("--set", 0) == 0) return where;  // an override: no line to show
  where.line = static_cast<int>(src.begin.line);
  where.column = static_cast<int>(src.begin.column);
  return where;
}

namespace {

std::string describe_node(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return fmt::format("string \"{}\"", printable(node.as_string()->get()));
    case toml::node_type::integer: return fmt::format("integer {}", node.as_integer()->get());
    case toml::node_type::floating_point: return fmt::format("number {}", node.as_floating_point()->get());
    case toml::node_type::boolean: return fmt::format("boolean {}", node.as_boolean()->get());
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

[[noreturn]] void fail(const toml::node& node, const ParamSpec& spec, const ParseContext& ctx, const std::string& what) {
  throw InputError(location_of(node.source()), fmt::format("{} {}: {}", ctx.label, spec.key, what));
}

std::string allowed_range(const ParamSpec& spec) {
  const bool has_unit = spec.kind == Kind::Real || spec.kind == Kind::Vector;
  const std::string unit = has_unit && !(spec.dimension == units::kDimensionless)
                               ? fmt::format(" {}", units::si_unit(spec.dimension))
                               : std::string();
  return fmt::format("{}{}", spec.range.str(), unit);
}

double parse_real(const toml::node& node, const ParamSpec& spec, const ParseContext& ctx) {
  double v = 0.0;
  if (auto i = node.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (auto f = node.as_floating_point()) {
    v = f->get();
  } else if (auto s = node.as_string()) {
    try {
      v = units::parse_as(s->get(), spec.dimension);
    } catch (const units::UnitError& e) {
      fail(node, spec, ctx, e.what());
    }
  } else {
    fail(node, spec, ctx,
         fmt::format("expected {} (a number in SI units, or a string with a unit such as \"{}\"), got {}",
                     units::describe(spec.dimension), spec.dimension == units::kDimensionless ? "5 %" : "1 " + units::si_unit(spec.dimension),
                     describe_node(node)));
  }
  if (!std::isfinite(v)) fail(node, spec, ctx, "the value must be finite");
  if (!spec.range.contains(v))
    fail(node, spec, ctx, fmt::format("{} is out of range; allowed: {}", format_value(spec, Value{v}), allowed_range(spec)));
  return v;
}

std::string parse_choice(const toml::node& node, const ParamSpec& spec, const ParseContext& ctx) {
  auto s = node.as_string();
  if (!s) fail(node, spec, ctx, fmt::format("expected one of \"{}\", got {}", fmt::join(spec.choices, "\", \""), describe_node(node)));
  const std::string& v = s->get();
  for (const auto& c : spec.choices)
    if (c == v) return v;
  fail(node, spec, ctx,
       fmt::format("\"{}\" is not allowed{}; allowed: \"{}\"", printable(v), did_you_mean(v, spec.choices),
                   fmt::join(spec.choices, "\", \"")));
}

// Rows [t, v_1, .., v_d]: each cell a number in SI or a string with a unit,
// times >= 0 and strictly increasing (a table that goes back in time has no
// meaning; one that stands still would make the velocity jump).
TableRows parse_time_table(const toml::node& node, const ParamSpec& spec, const ParseContext& ctx) {
  // One value per axis, or spec.table_columns values.
  const int columns = spec.table_columns > 0 ? spec.table_columns : ctx.dimension;
  const std::string values = spec.table_columns == 1 ? "v"
                             : ctx.dimension == 2    ? "v_x, v_y"
                                                     : "v_x, v_y, v_z";
  const std::string shape = fmt::format("rows [t, {}]", values);
  auto a = node.as_array();
  if (!a || a->empty())
    fail(node, spec, ctx, fmt::format("expected a non-empty array of {}, got {}", shape, a ? "an empty array" : describe_node(node)));
  TableRows rows;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& row_node = *a->get(k);
    ParamSpec cell = spec;  // each cell is read as a real of its column's unit
    cell.kind = Kind::Real;
    cell.key = fmt::format("{} (row {})", spec.key, k + 1);
    auto row = row_node.as_array();
    if (!row || static_cast<int>(row->size()) != 1 + columns)
      fail(row_node, cell, ctx,
           fmt::format("expected a row of {} numbers [t, {}]{}, got {}", 1 + columns, values,
                       spec.table_columns > 0 ? "" : fmt::format(" (the scenario is {}-D)", ctx.dimension),
                       row ? fmt::format("{} entries", row->size()) : describe_node(row_node)));
    ParamSpec time_cell = cell;
    time_cell.dimension = units::kTime;
    time_cell.range = at_least(0.0);
    std::vector<double> r{parse_real(*row->get(0), time_cell, ctx)};
    for (std::size_t c = 1; c < row->size(); ++c) r.push_back(parse_real(*row->get(c), cell, ctx));
    if (!rows.empty() && !(r[0] > rows.back()[0]))
      fail(*row->get(0), cell, ctx,
           fmt::format("the time {:g} s does not come after the time {:g} s of row {}; the times of the table must "
                       "increase strictly from row to row",
                       r[0], rows.back()[0], k));
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace

Value parse_value(const toml::node& node, const ParamSpec& spec, const ParseContext& ctx) {
  switch (spec.kind) {
    case Kind::Real: return parse_real(node, spec, ctx);
    case Kind::Integer: {
      auto i = node.as_integer();
      if (!i) fail(node, spec, ctx, fmt::format("expected an integer, got {}", describe_node(node)));
      const long long v = i->get();
      if (!spec.range.contains(static_cast<double>(v)))
        fail(node, spec, ctx, fmt::format("{} is out of range; allowed: {}", v, allowed_range(spec)));
      return v;
    }
    case Kind::Boolean: {
      auto b = node.as_boolean();
      if (!b) fail(node, spec, ctx, fmt::format("expected true or false, got {}", describe_node(node)));
      return b->get();
    }
    case Kind::Choice: return parse_choice(node, spec, ctx);
    case Kind::Text: {
      auto s = node.as_string();
      if (!s) fail(node, spec, ctx, fmt::format("expected a string, got {}", describe_node(node)));
      if (s->get().empty()) fail(node, spec, ctx, "must not be empty");
      // A name or path with an ESC or a NUL in it would drive the terminal
      // it is printed on, or be cut short by the system.
      if (std::any_of(s->get().begin(), s->get().end(), [](char c) {
            const auto u = static_cast<unsigned char>(c);
            return u < 0x20 || u == 0x7f;
          }))
        fail(
            node, spec, ctx,
            fmt::format("\"{}\" holds a control character; names, paths and other strings may hold printable "
                        "characters only",
                        printable(s->get())));
      return s->get();
    }
    case Kind::Vector: {
      auto a = node.as_array();
      if (!a)
        fail(node, spec, ctx, fmt::format("expected an array of {} components, got {}", ctx.dimension, describe_node(node)));
      if (static_cast<int>(a->size()) != ctx.dimension)
        fail(node, spec, ctx,
             fmt::format("expected {} components (the scenario is {}-D), got {}", ctx.dimension, ctx.dimension, a->size()));
      std::vector<double> v;
      for (const auto& e : *a) v.push_back(parse_real(e, spec, ctx));
      return v;
    }
    case Kind::ChoiceList: {
      auto a = node.as_array();
      if (!a) fail(node, spec, ctx, fmt::format("expected an array of strings, got {}", describe_node(node)));
      std::vector<std::string> v;
      for (const auto& e : *a) v.push_back(parse_choice(e, spec, ctx));
      return v;
    }
    case Kind::TimeTable: return parse_time_table(node, spec, ctx);
  }
  fail(node, spec, ctx, "unsupported parameter kind");
}

ParamValues parse_table(const toml::table& table, const Schema& schema, const ParseContext& ctx) {
  ParamValues out(&schema);
  out.set_table_location(location_of(table.source()));
  for (auto&& [key, node] : table) {
    const std::string k(key.str());
    const ParamSpec* spec = schema.find(k);
    if (!spec) {
      std::string hint = ctx.unknown_key_hint ? ctx.unknown_key_hint(k) : std::string();
      if (hint.empty()) hint = did_you_mean(k, schema.keys());
      throw InputError(location_of(key.source()),
                       fmt::format("unknown key '{}' in {}{}; valid keys: {}", k, ctx.label, hint, fmt::join(schema.keys(), ", ")));
    }
    out.set(k, parse_value(node, *spec, ctx), location_of(node.source()), false);
  }
  for (const auto& spec : schema.params) {
    if (out.has(spec.key)) continue;
    const auto& def = (ctx.dimension == 2 && spec.value_2d) ? spec.value_2d : spec.value;
    if (def) {
      out.set(spec.key, *def, out.table_location(), true);
    } else if (spec.required()) {
      throw InputError(out.table_location(), fmt::format("{}: the required key '{}' is missing ({}: {})", ctx.label,
                                                         spec.key, kind_name(spec), spec.doc));
    }
    // Otherwise the default is derived later by the loader (default_note).
  }
  return out;
}

}  // namespace mpsoil::params
