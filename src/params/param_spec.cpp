#include "params/param_spec.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

namespace mpsoil::params {

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool lo_ok = min_inclusive ? v >= min : v > min;
  const bool hi_ok = max_inclusive ? v <= max : v < max;
  return lo_ok && hi_ok;
}

bool Range::bounded() const { return std::isfinite(min) || std::isfinite(max); }

namespace {
// Whole numbers up to a million in full (iteration limits), the rest short
// (1e+14, not 100000000000000).
std::string bound_text(double v) {
  return std::abs(v) <= 1e7 && v == std::floor(v) ? fmt::format("{:.0f}", v) : fmt::format("{:g}", v);
}
}  // namespace

std::string Range::str() const {
  const bool has_lo = std::isfinite(min), has_hi = std::isfinite(max);
  if (has_lo && has_hi)
    return fmt::format("{}{}, {}{}", min_inclusive ? "[" : "(", bound_text(min), bound_text(max),
                       max_inclusive ? "]" : ")");
  if (has_lo) return fmt::format("{} {}", min_inclusive ? ">=" : ">", bound_text(min));
  if (has_hi) return fmt::format("{} {}", max_inclusive ? "<=" : "<", bound_text(max));
  return "any";
}

const ParamSpec* Schema::find(std::string_view key) const {
  for (const auto& p : params)
    if (p.key == key) return &p;
  return nullptr;
}

std::vector<std::string> Schema::keys() const {
  std::vector<std::string> k;
  for (const auto& p : params) k.push_back(p.key);
  return k;
}

ParamSpec real(std::string key, units::Dimension dim, std::optional<double> def, Range range, std::string doc) {
  ParamSpec s{.key = std::move(key), .kind = Kind::Real, .dimension = dim, .range = range, .doc = std::move(doc)};
  if (def) s.value = *def;
  return s;
}

ParamSpec integer(std::string key, std::optional<long long> def, Range range, std::string doc) {
  ParamSpec s{.key = std::move(key), .kind = Kind::Integer, .range = range, .doc = std::move(doc)};
  if (def) s.value = *def;
  return s;
}

ParamSpec boolean(std::string key, bool def, std::string doc) {
  return ParamSpec{.key = std::move(key), .kind = Kind::Boolean, .value = Value{def}, .doc = std::move(doc)};
}

ParamSpec choice(std::string key, std::optional<std::string> def, std::vector<std::string> choices, std::string doc) {
  ParamSpec s{.key = std::move(key), .kind = Kind::Choice, .choices = std::move(choices), .doc = std::move(doc)};
  if (def) s.value = *def;
  return s;
}

ParamSpec text(std::string key, std::optional<std::string> def, std::string doc) {
  ParamSpec s{.key = std::move(key), .kind = Kind::Text, .doc = std::move(doc)};
  if (def) s.value = *def;
  return s;
}

ParamSpec vector(std::string key, units::Dimension dim, std::optional<std::vector<double>> def, std::string doc) {
  ParamSpec s{.key = std::move(key), .kind = Kind::Vector, .dimension = dim, .doc = std::move(doc)};
  if (def) s.value = *def;
  return s;
}

ParamSpec choice_list(std::string key, std::vector<std::string> def, std::vector<std::string> choices,
                      std::string doc) {
  return ParamSpec{.key = std::move(key),
                   .kind = Kind::ChoiceList,
                   .value = Value{std::move(def)},
                   .choices = std::move(choices),
                   .doc = std::move(doc)};
}

ParamSpec time_table(std::string key, units::Dimension dim, std::string doc) {
  ParamSpec s{.key = std::move(key), .kind = Kind::TimeTable, .dimension = dim, .doc = std::move(doc)};
  s.default_note = "none";
  return s;
}

ParamSpec scalar_time_table(std::string key, units::Dimension dim, Range range, std::string doc) {
  ParamSpec s = time_table(std::move(key), dim, std::move(doc));
  s.table_columns = 1;
  s.range = range;
  return s;
}

ParamSpec with_default_note(ParamSpec spec, std::string note) {
  spec.default_note = std::move(note);
  return spec;
}

ParamSpec with_search(ParamSpec spec, SearchHint hint) {
  spec.search = std::move(hint);
  return spec;
}

Range at_least(double v) { return Range{.min = v}; }
Range greater_than(double v) { return Range{.min = v, .min_inclusive = false}; }
Range between(double lo, double hi) { return Range{.min = lo, .max = hi}; }

std::string kind_name(const ParamSpec& spec) {
  switch (spec.kind) {
    case Kind::Real:
      return spec.dimension == units::kDimensionless ? "number" : fmt::format("number [{}]", units::si_unit(spec.dimension));
    case Kind::Integer: return "integer";
    case Kind::Boolean: return "boolean";
    case Kind::Choice: return "string";
    case Kind::Text: return "string";
    case Kind::Vector:
      return spec.dimension == units::kDimensionless ? "vector"
                                                      : fmt::format("vector [{}]", units::si_unit(spec.dimension));
    case Kind::ChoiceList: return "list of strings";
    case Kind::TimeTable:
      if (spec.table_columns == 1)
        return fmt::format("table of rows [t [s], {}]", spec.dimension == units::kDimensionless
                                                            ? "value"
                                                            : units::si_unit(spec.dimension));
      return fmt::format("table of rows [t [s], {} per axis]",
                         spec.dimension == units::kDimensionless ? "value" : units::si_unit(spec.dimension));
  }
  return "value";
}

std::string format_value(const ParamSpec& spec, const Value& value) {
  const std::string unit =
      (spec.kind == Kind::Real || spec.kind == Kind::Vector) && !(spec.dimension == units::kDimensionless)
          ? " " + units::si_unit(spec.dimension)
          : "";
  return std::visit(
      [&](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) return fmt::format("{:g}{}", v, unit);
        else if constexpr (std::is_same_v<T, long long>) return fmt::format("{}", v);
        else if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return fmt::format("\"{}\"", v);
        else if constexpr (std::is_same_v<T, std::vector<double>>) return fmt::format("[{:g}]{}", fmt::join(v, ", "), unit);
        else if constexpr (std::is_same_v<T, TableRows>) {
          std::vector<std::string> rows;
          for (const auto& r : v) rows.push_back(fmt::format("[{:g}]", fmt::join(r, ", ")));
          return fmt::format("[{}] (t in s, values in{})", fmt::join(rows, ", "), unit.empty() ? " SI" : unit);
        } else return fmt::format("[{}]", fmt::join(v, ", "));
      },
      value);
}

}  // namespace mpsoil::params
