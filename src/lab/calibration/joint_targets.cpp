#include "lab/calibration/joint_targets.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "lab/calibration/calibrate.hpp"
#include "params/closest.hpp"
#include "params/toml_parse.hpp"

namespace mpsoil::calibration {

using namespace params;

namespace {
// A measurement without a stated uncertainty is taken as this share of its
// value (of the peak, for a curve): the repeatability of a careful UCT
// (JIS A 1216 specimens of one sample scatter by a few per cent).
constexpr double kDefaultRelativeUncertainty = 0.02;
}  // namespace

const Schema& calibrate_target_schema() {
  static const Schema s{
      .name = "calibrate.targets",
      .doc =
          "One measurement of a joint calibration (`[[calibrate.targets]]`, one table each): the lab test "
          "run "
          "with the settings of `set` (keys of the test's section, e.g. `set = { strain_rate = \"10 %/min\" "
          "}`, or quoted paths of other sections, `\"time_step.dt_max\" = \"1 s\"`), and either one of its "
          "results (`result`, `value`, `uncertainty`) or a measured curve "
          "(`curve`, `uncertainty` of each point). Targets with the same `set` share one simulation. The "
          "fit minimises sum weight (simulated - measured)^2 / uncertainty^2 over every target "
          "(docs/joint-calibration.md).",
      .params = {
          with_default_note(text("name", std::nullopt, "a label for tables and plots"), "target N"),
          with_default_note(
              text("result", std::nullopt,
                   "the test's result this target measures, by its label or key (UCT: q_u, eps_f, E50, "
                   "eps_yield, fluid_max)"),
              "none (give this or curve)"),
          with_default_note(
              text("value", std::nullopt, "the measured value, with its unit (\"64.69 kPa\", \"4.73 %\")"),
              "none (needed with result)"),
          with_default_note(
              text("curve", std::nullopt,
                   "CSV of a measured curve, relative to the file, with a header that gives the units "
                   "(docs/measured-curves.md)"),
              "none"),
          with_default_note(text("uncertainty", std::nullopt,
                                 "one standard deviation of the measurement (of each point of a curve), "
                                 "with its unit or in % of the value (of the curve's peak)"),
                            "2 %"),
          real("weight", units::kDimensionless, 1.0, greater_than(0.0),
               "multiplies this target's squared residuals"),
      }};
  return s;
}

std::string JointTarget::shown(double si) const {
  if (!result) return fmt::format("{:.4g} kPa", si * 1e-3);
  return fmt::format("{} {}", fmt::format(fmt::runtime(result->format), si * result->unit_scale),
                     result->unit);
}

std::string JointTarget::describe() const {
  if (result) return fmt::format("{} = {} ± {}", result->label, shown(value), shown(uncertainty));
  return fmt::format("curve {} ({} points, ± {:.3g} kPa each)", curve_file, curve.size(), uncertainty * 1e-3);
}

namespace {

const lab::ResultSpec* find_result(const lab::LabTestInfo& test, const std::string& name) {
  for (const lab::ResultSpec& r : test.results)
    if (r.label == name || r.key == name) return &r;
  return nullptr;
}

// A value given with its unit, in the dimension of `unit` (the result's
// shown unit). A bare number is refused: 4.73 could be a fraction or a
// per cent, 64.69 Pa or kPa.
double parse_measured(const std::string& text, const std::string& unit, const SourceLocation& where,
                      const std::string& what) {
  if (text.find_first_not_of("0123456789.eE+- ") == std::string::npos)
    throw InputError(where, fmt::format("[[calibrate.targets]] {}: '{}' has no unit; write it with one, "
                                        "e.g. \"{} {}\"",
                                        what, text, text, unit));
  units::Quantity q, expected;
  try {
    q = units::parse_quantity(text);
    expected = units::parse_quantity("1 " + unit);
  } catch (const units::UnitError& e) {
    throw InputError(where, fmt::format("[[calibrate.targets]] {}: '{}': {}", what, text, e.what()));
  }
  if (q.dimension != expected.dimension)
    throw InputError(where, fmt::format("[[calibrate.targets]] {}: '{}' is a {}; this result is a {} (e.g. "
                                        "\"1 {}\")",
                                        what, text, units::describe(q.dimension),
                                        units::describe(expected.dimension), unit));
  return q.value;
}

// The text of a TOML value as --set takes it.
std::string setting_text(const toml::node& node) {
  if (const auto* s = node.as_string()) return s->get();
  if (const auto* d = node.as_floating_point()) return trials::exact_text(d->get());
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  throw InputError(location_of(node.source()),
                   "[[calibrate.targets]] set: values must be numbers, strings or booleans");
}

JointTarget read_target(toml::table table, int index, const trials::StudyInput& input,
                        const std::vector<FreeParameter>& free) {
  JointTarget t;
  t.where = location_of(table.source());
  const lab::LabTestInfo& test = *input.test;
  if (toml::node* set = table.get("set")) {
    const toml::table* st = set->as_table();
    if (!st)
      throw InputError(location_of(set->source()),
                       "[[calibrate.targets]] set must be a table of the test's keys, e.g. set = { "
                       "strain_rate = \"10 %/min\" }");
    for (const auto& [k, node] : *st) {
      const std::string key(k.str());
      const SourceLocation where = location_of(node.source());
      if (key.find('.') != std::string::npos) {  // a full path of another section: checked with the test
        t.settings.push_back({key, setting_text(node)});
        continue;
      }
      if (!test.schema().find(key))
        throw InputError(where, fmt::format("[[calibrate.targets]] set: [{}] has no key '{}'{}", test.name,
                                            key, did_you_mean(key, test.schema().keys())));
      for (const FreeParameter& p : free)
        if (p.name == key)
          throw InputError(where,
                           fmt::format("[[calibrate.targets]] set: {} is free; a target cannot fix it", key));
      t.settings.push_back({test.name + "." + key, setting_text(node)});
    }
    table.erase("set");
  }
  const ParamValues v =
      parse_table(table, calibrate_target_schema(),
                  ParseContext{.dimension = 3, .label = fmt::format("[[calibrate.targets]] #{}", index + 1)});
  t.name = v.has("name") ? v.string("name") : fmt::format("target {}", index + 1);
  t.weight = v.real("weight");
  const bool has_result = v.has("result"), has_curve = v.has("curve");
  if (has_result == has_curve)
    throw InputError(t.where, fmt::format("[[calibrate.targets]] '{}': give either result (with value) or "
                                          "curve, {}",
                                          t.name, has_result ? "not both" : "one of them"));
  // An uncertainty in % is a share of the value (of a curve's peak), except
  // for a result that is itself in % (a strain), where it is absolute.
  const std::string uncertainty_text = v.has("uncertainty") ? v.string("uncertainty") : "";
  const SourceLocation u_where = v.has("uncertainty") ? v.where("uncertainty") : t.where;
  const auto uncertainty = [&](double value, const std::string& unit) {
    if (uncertainty_text.empty()) return kDefaultRelativeUncertainty * std::abs(value);
    const bool in_percent = uncertainty_text.back() == '%';
    if (in_percent && unit != "%")
      return parse_measured(uncertainty_text, "%", u_where, "uncertainty") * std::abs(value);
    return parse_measured(uncertainty_text, unit, u_where, "uncertainty");
  };
  if (has_result) {
    const std::string name = v.string("result");
    t.result = find_result(test, name);
    if (!t.result) {
      std::vector<std::string> names;
      for (const lab::ResultSpec& r : test.results) names.push_back(r.label);
      throw InputError(v.where("result"),
                       fmt::format("[[calibrate.targets]] result: the {} has no result '{}'{}; results: {}",
                                   test.title, name, did_you_mean(name, names), fmt::join(names, ", ")));
    }
    if (!v.has("value"))
      throw InputError(
          t.where,
          fmt::format("[[calibrate.targets]] '{}': result = \"{}\" needs value = \"...\"", t.name, name));
    t.value = parse_measured(v.string("value"), t.result->unit, v.where("value"), "value");
    t.uncertainty = uncertainty(t.value, t.result->unit);
  } else {
    if (v.has("value"))
      throw InputError(v.where("value"),
                       "[[calibrate.targets]]: value belongs to a result target, not a curve");
    t.curve_file = input.resolve(v.string("curve")).string();
    t.curve = uct::read_measured_curve(t.curve_file, "[[calibrate.targets]] curve", true);
    if (t.curve.size() < 3)
      throw InputError(
          fmt::format("{}: a target curve needs at least 3 points ([[calibrate.targets]])", t.curve_file));
    double peak = 0;
    for (const auto& [e, s] : t.curve) peak = std::max(peak, std::abs(s));
    t.uncertainty = uncertainty(peak, "kPa");
  }
  if (!(t.uncertainty > 0))
    throw InputError(u_where, fmt::format("[[calibrate.targets]] '{}': the uncertainty must be > 0", t.name));
  return t;
}

}  // namespace

std::vector<JointTarget> read_joint_targets(toml::array targets, const trials::StudyInput& input,
                                            const std::vector<FreeParameter>& free) {
  std::vector<JointTarget> out;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    toml::node& node = *targets.get(i);
    if (!node.is_table())
      throw InputError(location_of(node.source()),
                       "[calibrate]: targets must be an array of tables ([[calibrate.targets]])");
    // Moved, not copied: toml++ keeps a node's file:line only then.
    out.push_back(read_target(std::move(*node.as_table()), static_cast<int>(i), input, free));
  }
  if (out.empty()) throw InputError("[calibrate]: targets is empty; give at least one [[calibrate.targets]]");
  return out;
}

std::optional<double> simulated_value(const JointTarget& target, const trials::TrialResult& trial) {
  if (!target.result || !trial.has_result(target.result->key)) return std::nullopt;
  return trial.result(target.result->key);
}

std::optional<Eigen::VectorXd> target_residuals(const JointTarget& t, const trials::TrialResult& trial,
                                                const uct::Curve& trial_curve) {
  const double scale = std::sqrt(t.weight) / t.uncertainty;
  if (t.result) {
    const std::optional<double> sim = simulated_value(t, trial);
    if (!sim) return std::nullopt;
    return Eigen::VectorXd::Constant(1, scale * (*sim - t.value));
  }
  if (trial_curve.empty() || trial.status == "failed") return std::nullopt;
  Eigen::VectorXd r(static_cast<Eigen::Index>(t.curve.size()));
  // Points past the end of the simulated curve count as zero stress, as in
  // the single-test curve fit (calibrate.hpp curve_gap).
  for (std::size_t i = 0; i < t.curve.size(); ++i)
    r[static_cast<Eigen::Index>(i)] =
        scale * (uct::interpolate(trial_curve, t.curve[i].first).value_or(0.0) - t.curve[i].second);
  return r;
}

}  // namespace mpsoil::calibration
