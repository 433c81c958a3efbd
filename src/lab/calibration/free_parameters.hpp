#pragma once
// The material parameters a calibration may fit: those that a material
// model (models/) or the common material keys declare with a search hint
// (params::SearchHint), each also a [uct] key that overrides the soil's
// value. A new model's parameters are calibratable without a change here.
#include <string>
#include <string_view>
#include <vector>

namespace mpsoil::calibration {

struct Calibratable {
  std::string name;     // the parameter (and [uct] key), e.g. "plastic_viscosity"
  double lower, upper;  // default bounds [SI]
  bool log_scale;       // search in log(value): the parameter spans decades
  std::string unit;     // for tables and plots
  double unit_scale;    // SI value x unit_scale = shown value
  // How q_u of the rigid-state soil scales with the parameter, q_u ~ x^k
  // (0: no law to use). It only guides the first steps of a search.
  double response_exponent;
  // Which tests determine it, for a report that finds the data do not
  // ("a slump test or a UCT fast enough to yield").
  std::string identified_by;
};

// A calibratable parameter as a calibration uses it: its declaration with
// the bounds of [calibrate.bounds] in place of the defaults.
struct FreeParameter : Calibratable {
  std::string section;  // the test's section, whose key of this name overrides the material's
  std::string setting_path() const { return section + "." + name; }
  // Search coordinate: log(value) or value.
  double to_search(double v) const;
  double from_search(double u) const;
};

// Every model's, the first model's hint where two share a name (for the
// list of names); find_calibratable with the tested material's model takes
// that model's own declaration (a yield stress means another thing to each).
const std::vector<Calibratable>& calibratable_parameters();
const Calibratable* find_calibratable(const std::string& name, std::string_view model = {});
std::vector<std::string> calibratable_names();

}  // namespace mpsoil::calibration
