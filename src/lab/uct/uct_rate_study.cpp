#include "lab/uct/uct_rate_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "lab/uct/rate_dependence.hpp"
#include "lab/uct/uct_test.hpp"
#include "output/svg_plot.hpp"
#include "units/units.hpp"

namespace mpsoil::uct {

namespace {

constexpr const char* kRatePath = "uct.strain_rate";

// The points' other settings must be the same for a rate study.
bool only_the_rate_varies(std::span<const lab::StudyPoint> points) {
  std::map<std::string, std::string> others;
  for (const lab::StudyPoint& p : points) {
    bool has_rate = false;
    std::map<std::string, std::string> mine;
    for (const auto& [path, value] : p.settings) {
      if (path == kRatePath)
        has_rate = true;
      else
        mine[path] = value;
    }
    if (!has_rate) return false;
    if (&p == &points.front())
      others = mine;
    else if (mine != others)
      return false;
  }
  return true;
}

// A point's value text: a plain number (SI, as a range writes it) or a rate
// with its unit (checked by the sweep before anything ran).
double rate_value(const std::string& text) {
  const units::Quantity q = units::parse_quantity(text);
  return q.value;
}

std::optional<BinghamParameters> bingham_of(const lab::LabCase& test) {
  const MaterialSpec* m = lab::tested_material(test);
  if (!m || m->model != "bingham") return std::nullopt;
  return BinghamParameters{.yield_stress = m->model_params.real("yield_stress"),
                           .plastic_viscosity = m->model_params.real("plastic_viscosity"),
                           .yield_parameter = m->model_params.real("yield_parameter")};
}

std::optional<double> result(const lab::StudyPoint& p, const char* key) {
  const auto it = p.results.find(key);
  return it == p.results.end() ? std::nullopt : std::optional<double>(it->second);
}

std::string cell(const std::optional<double>& v, double scale, const char* spec) {
  return v ? fmt::format(fmt::runtime(spec), *v * scale) : std::string("-");
}

const char* branch_name(RateBranch b) {
  return b == RateBranch::Rigid ? "rigid" : b == RateBranch::Knee ? "knee" : "flowing";
}

std::string plot(const std::vector<RatePoint>& pts, int dimension,
                 const std::optional<BinghamParameters>& m) {
  PlotSeries rigid{.label = "UCT: rigid branch", .color = "#1f77b4", .line = false};
  PlotSeries knee{.label = "UCT: partly fluid (knee)", .color = "#ff7f0e", .line = false};
  PlotSeries flowing{.label = "UCT: flowing", .color = "#d62728", .line = false};
  double lo = HUGE_VAL, hi = 0;
  for (const RatePoint& p : pts) {
    if (!p.strength) continue;
    const RateBranch b = p.branch();
    (b == RateBranch::Rigid  ? rigid
     : b == RateBranch::Knee ? knee
                             : flowing)
        .points.emplace_back(p.true_rate(), *p.strength);
    lo = std::min(lo, p.true_rate());
    hi = std::max(hi, p.true_rate());
  }
  std::vector<PlotSeries> series{rigid, knee, flowing};
  if (m && hi > 0) {
    PlotSeries h{.label = "homogeneous specimen", .color = "#555555", .dashed = true};
    const HomogeneousUniaxial hu{dimension};
    for (int i = 0; i <= 60; ++i) {
      const double r = lo * std::pow(hi / lo, i / 60.0);
      h.points.emplace_back(r, hu.stress(*m, r));
    }
    series.push_back(h);
  }
  return svg_line_plot(PlotSpec{.title = "UCT strength against strain rate",
                                .x_label = "strain rate at q_u [%/min] (plate speed / height at eps_f)",
                                .y_label = "q_u [kPa]",
                                .x_scale = kPercentPerMinute,
                                .y_scale = 1e-3,
                                .log_x = true},
                       series);
}

}  // namespace

std::optional<lab::SweepAnalysis> analyse_uct_sweep(std::span<const lab::StudyPoint> points) {
  if (points.size() < 2 || !only_the_rate_varies(points)) return std::nullopt;
  std::vector<RatePoint> pts;
  for (const lab::StudyPoint& p : points) {
    RatePoint r;
    for (const auto& [path, value] : p.settings)
      if (path == kRatePath) r.nominal_rate = rate_value(value);
    if (p.status != "failed" && p.status != "rejected") {
      r.strength = result(p, kStrengthResult);
      r.failure_strain = result(p, kFailureStrainResult);
    }
    r.max_fluid_fraction = result(p, "max_fluid_fraction").value_or(0.0);
    pts.push_back(r);
  }
  const int dimension = points.front().test.scenario.dimension;
  const std::optional<BinghamParameters> material = bingham_of(points.front().test);
  const RateDependence d = analyse_rate_dependence(pts, dimension, material);
  const HomogeneousUniaxial h{dimension};

  std::string md = fmt::format(
      "\n## Rate dependence\n\nq_u against the strain rate, with the homogeneous {} response of the tested "
      "soil at the rate and strain where q_u was read (the plate speed over the height at eps_f); "
      "docs/rate-dependence.md gives the formulas.\n\n",
      dimension == 3 ? "uniaxial" : "plane-strain");
  if (material)
    md += fmt::format(
        "Tested soil: tau_y = {:.4g} kPa, eta_p = {:.4g} Pa s, C_y = {:.3g}: eta_r = {:.4g} Pa s, gamma_c = "
        "{:.3g} 1/s, homogeneous yield above {:.3g} %/min.\n\n",
        material->yield_stress * 1e-3, material->plastic_viscosity, material->yield_parameter,
        material->rigid_viscosity(), material->critical_shear_rate(),
        h.critical_rate(*material) * kPercentPerMinute);
  md +=
      "| rate [%/min] | q_u [kPa] | eps_f [%] | first yield at [%] | fluid max [%] | branch | "
      "homogeneous [kPa] | q_u / homogeneous |\n|---|---|---|---|---|---|---|---|\n";
  nlohmann::json jpoints = nlohmann::json::array();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const RatePoint& r = pts[i];
    const std::optional<double> hq =
        material ? std::optional<double>(h.stress(*material, r.true_rate())) : std::nullopt;
    md += fmt::format("| {:.4g} | {} | {} | {} | {} | {} | {} | {} |\n", r.nominal_rate * kPercentPerMinute,
                      cell(r.strength, 1e-3, "{:.2f}"), cell(r.failure_strain, 100, "{:.2f}"),
                      cell(result(points[i], "strain_at_first_yield"), 100, "{:.2f}"),
                      cell(result(points[i], "max_fluid_fraction"), 100, "{:.1f}"), branch_name(r.branch()),
                      cell(hq, 1e-3, "{:.2f}"),
                      r.strength && hq ? fmt::format("{:.3f}", *r.strength / *hq) : "-");
    jpoints.push_back({{"strain_rate_per_s", r.nominal_rate},
                       {"true_rate_per_s", r.true_rate()},
                       {"qu_Pa", r.strength ? nlohmann::json(*r.strength) : nlohmann::json()},
                       {"max_fluid_fraction", r.max_fluid_fraction},
                       {"branch", branch_name(r.branch())},
                       {"homogeneous_Pa", hq ? nlohmann::json(*hq) : nlohmann::json()}});
  }
  md +=
      "\n![q_u against the strain rate](rate_dependence.svg)\n\nWhat these rates determine. Branch: rigid "
      "under 10 % of the specimen fluid, flowing over 90 %, the knee between (not fitted). Apparent values: "
      "the homogeneous formulas fitted to the UCT, so they include the effect of the plates and gravity:\n\n";
  for (const std::string& s : d.determined) md += "- " + s + "\n";
  for (const std::string& s : d.undetermined) md += "- **not determined**: " + s + "\n";
  const auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  nlohmann::json j = {{"dimension", dimension},
                      {"points", jpoints},
                      {"rigid_points", d.rigid_points},
                      {"knee_points", d.knee_points},
                      {"flowing_points", d.flowing_points},
                      {"apparent_rigid_viscosity_Pa_s", opt(d.apparent_rigid_viscosity)},
                      {"apparent_yield_stress_Pa", opt(d.apparent_yield_stress)},
                      {"apparent_plastic_viscosity_Pa_s", opt(d.apparent_plastic_viscosity)},
                      {"determined", d.determined},
                      {"not_determined", d.undetermined}};
  if (material)
    j["material"] = {{"yield_stress_Pa", material->yield_stress},
                     {"plastic_viscosity_Pa_s", material->plastic_viscosity},
                     {"yield_parameter", material->yield_parameter},
                     {"rigid_viscosity_Pa_s", material->rigid_viscosity()},
                     {"homogeneous_critical_rate_per_s", h.critical_rate(*material)}};
  return lab::SweepAnalysis{.markdown = md,
                            .files = {{"rate_dependence.svg", plot(pts, dimension, material)},
                                      {"rate_dependence.json", j.dump(2) + "\n"}}};
}

}  // namespace mpsoil::uct
