#pragma once
// One declaration per parameter: name, kind, unit, default, range and doc.
// That declaration alone drives parsing, validation, defaults, the listing
// of `mpsoil check` and the generated reference in docs/scenario.md.
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "units/units.hpp"

namespace mpsoil::params {

enum class Kind {
  Real,        // a number or a string with a unit, converted to SI
  Integer,     // a whole number
  Boolean,     // true / false
  Choice,      // one string out of `choices`
  Text,        // any string (names, paths)
  Vector,      // one real per spatial dimension (2 or 3), each with optional unit
  ChoiceList,  // a list of strings out of `choices`
  TimeTable,   // rows [t, v_1 .. v_d]: a time [s] and one real per spatial dimension of `dimension`
};

// A TimeTable is a list of rows, each {t, v_1, .., v_d}.
using TableRows = std::vector<std::vector<double>>;
using Value =
    std::variant<double, long long, bool, std::string, std::vector<double>, std::vector<std::string>, TableRows>;

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  bool contains(double v) const;
  bool bounded() const;
  std::string str() const;  // "[2, 4.5]", "> 0", ...
};

// How a calibration (lab/calibration/) searches a material parameter: its
// default interval [SI], whether on a log scale (it spans decades), how the
// material's strength scales with it, strength ~ x^k (0: no law; it only
// guides the first steps of a search), and the unit that tables show it in.
struct SearchHint {
  double lower = 0.0, upper = 0.0;
  bool log_scale = false;
  double strength_exponent = 0.0;
  std::string unit;         // e.g. "kPa"
  double unit_scale = 1.0;  // SI value x unit_scale = shown value
  // The lab tests that determine it: a joint calibration's report names
  // them for a parameter its data leave undetermined.
  std::string identified_by;
};

struct ParamSpec {
  std::string key;
  Kind kind = Kind::Real;
  units::Dimension dimension;   // Real and Vector only
  std::optional<Value> value;   // default; nullopt: required, unless `default_note` explains
  std::optional<Value> value_2d;  // a different default for 2-D scenarios
  Range range;                   // Real, Integer and each Vector component
  std::vector<std::string> choices;  // Choice and ChoiceList
  int table_columns = 0;             // TimeTable: values per row after t; 0: one per spatial dimension
  std::string doc;
  std::string default_note;  // for defaults derived at load ("bounding box of the bodies")
  std::optional<SearchHint> search;  // a material parameter a calibration may fit

  bool required() const { return !value && default_note.empty(); }
};

// A table of parameters: a scenario section, a material model, a body shape.
struct Schema {
  std::string name;  // e.g. "simulation", "materials.<name> (model newtonian)"
  std::string doc;
  std::vector<ParamSpec> params;

  const ParamSpec* find(std::string_view key) const;
  std::vector<std::string> keys() const;
};

// Builders that keep declarations short and readable.
ParamSpec real(std::string key, units::Dimension dim, std::optional<double> def, Range range, std::string doc);
ParamSpec integer(std::string key, std::optional<long long> def, Range range, std::string doc);
ParamSpec boolean(std::string key, bool def, std::string doc);
ParamSpec choice(std::string key, std::optional<std::string> def, std::vector<std::string> choices, std::string doc);
ParamSpec text(std::string key, std::optional<std::string> def, std::string doc);
ParamSpec vector(std::string key, units::Dimension dim, std::optional<std::vector<double>> def, std::string doc);
ParamSpec choice_list(std::string key, std::vector<std::string> def, std::vector<std::string> choices,
                      std::string doc);
// A table in time: rows [t, v_1, .., v_d] with t >= 0 strictly increasing and
// each v of dimension `dim`; never defaulted (absent means "no table").
ParamSpec time_table(std::string key, units::Dimension dim, std::string doc);
// The same with one value per row, [t, v], each v in `range`.
ParamSpec scalar_time_table(std::string key, units::Dimension dim, Range range, std::string doc);

// A parameter without a default whose absence means something: `note` says
// what (e.g. "the material's", "none"); docs and `mpsoil check` show it.
ParamSpec with_default_note(ParamSpec spec, std::string note);
// A material parameter that calibrations may fit, searched as `hint` says.
ParamSpec with_search(ParamSpec spec, SearchHint hint);

Range at_least(double v);
Range greater_than(double v);
Range between(double lo, double hi);

// The ranges of material properties: positive, and bounded by what a
// material can be, so that a mistyped exponent (1e308 Pa*s) is refused here
// and not by a linear solve that overflows. Glacier ice is 1e13 Pa*s, the
// densest element 2.3e4 kg/m^3, the strongest steels 2e9 Pa.
inline constexpr Range kViscosityRange{.min = 0.0, .max = 1e14, .min_inclusive = false};
inline constexpr Range kDensityRange{.min = 0.0, .max = 1e5, .min_inclusive = false};
inline constexpr Range kStressRange{.min = 0.0, .max = 1e10, .min_inclusive = false};

// The name of a kind as shown in messages and docs ("number", "integer", ...).
std::string kind_name(const ParamSpec& spec);
// A value rendered for messages, docs and `mpsoil check`, in SI units.
std::string format_value(const ParamSpec& spec, const Value& value);

}  // namespace mpsoil::params
