#include "lab/calibration/calibrate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "lab/calibration/bracketing_root.hpp"
#include "lab/calibration/nlopt_search.hpp"

namespace mpsoil::calibration {

using trials::TrialResult;

std::vector<trials::Setting> trial_settings(const CalibrationSpec& spec, const std::vector<double>& x) {
  std::vector<trials::Setting> s = spec.extra_settings;
  if (spec.fixed_yield_stress)
    s.push_back({spec.test->name + ".yield_stress", trials::exact_text(*spec.fixed_yield_stress)});
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    s.push_back({spec.free[i].setting_path(), trials::exact_text(x[i])});
  return s;
}

double curve_gap(const uct::Curve& target, const uct::Curve& trial) {
  double peak = 0, sum = 0;
  for (const auto& [e, s] : target) peak = std::max(peak, std::abs(s));
  if (peak <= 0) peak = 1;
  for (const auto& [e, s] : target) {
    const double sim = uct::interpolate(trial, e).value_or(0.0);
    sum += (sim - s) * (sim - s);
  }
  return std::sqrt(sum / static_cast<double>(target.size())) / peak;
}

namespace {

double strength_error(const CalibrationSpec& spec, const TrialResult& r) {
  const double q = has_strength(r) ? *trial_qu(r) : 0.0;
  return q / *spec.target_qu - 1.0;
}

double strain_error(const CalibrationSpec& spec, const TrialResult& r) {
  if (!has_strength(r) || !trial_eps_f(r)) return 1.0;
  return *trial_eps_f(r) / *spec.target_strain - 1.0;
}

}  // namespace

double objective(const CalibrationSpec& spec, const TrialResult& r, const uct::Curve& curve) {
  if (!spec.target_curve.empty()) {
    const double g = has_strength(r) ? curve_gap(spec.target_curve, curve) : 1.0;
    return g * g;
  }
  const double eq = strength_error(spec, r);
  double j = eq * eq;
  if (spec.target_strain) {
    const double ee = strain_error(spec, r);
    j += spec.strain_weight * ee * ee;
  }
  return j;
}

bool meets_target(const CalibrationSpec& spec, const TrialResult& r, const uct::Curve& curve) {
  if (!has_strength(r)) return false;
  if (!spec.target_curve.empty()) return curve_gap(spec.target_curve, curve) <= spec.curve_tolerance;
  if (std::abs(strength_error(spec, r)) > spec.tolerance) return false;
  return !spec.target_strain || std::abs(strain_error(spec, r)) <= spec.strain_tolerance;
}

CalibrationOutcome calibrate(const CalibrationSpec& spec, const std::vector<double>& start,
                             trials::TrialExecutor& executor, const std::filesystem::path& study_dir) {
  CalibrationOutcome out;
  // Every trial is scored once, as it arrives (a curve target reads its
  // uct.csv then); the closest so far is the outcome's best (the first that
  // meets the target, when one does).
  struct Score {
    double objective;
    bool met;
  };
  std::vector<Score> scores;
  double best = std::numeric_limits<double>::infinity();
  const auto run_batch = [&](const std::vector<std::vector<double>>& xs) {
    std::vector<trials::TrialRequest> batch;
    for (const auto& x : xs) batch.push_back(trials::TrialRequest{trial_settings(spec, x)});
    std::vector<TrialResult> results = executor.run(batch);
    for (std::size_t i = 0; i < results.size(); ++i) {
      const uct::Curve curve =
          spec.target_curve.empty()
              ? uct::Curve{}
              : trials::read_trial_curve(study_dir / results[i].out_dir, spec.test->curve);
      const Score sc{objective(spec, results[i], curve), meets_target(spec, results[i], curve)};
      const double rank = sc.met ? -1.0 : sc.objective;
      if (rank < best) best = rank, out.best = static_cast<int>(out.trials.size());
      scores.push_back(sc);
      out.trials.push_back(results[i]);
      out.values.push_back(xs[i]);
    }
    return results;
  };

  if (spec.root_problem()) {
    const FreeParameter& p = spec.free[0];
    // Start from the soil's own value when the response has a law to step along.
    const bool stepped = p.log_scale && p.response_exponent != 0.0;
    out.method = stepped ? fmt::format(
                               "root finder on log q_u: steps along q_u ~ {}^{:g} from the soil's value, "
                               "then Brent-Dekker inside the bracket",
                               p.name, p.response_exponent)
                         : "root finder on log q_u: both bounds, then Brent-Dekker inside the bracket";
    RootSearchOptions ro{.lower = p.to_search(p.lower),
                         .upper = p.to_search(p.upper),
                         .tolerance = spec.tolerance,
                         .max_evaluations = spec.max_trials};
    if (stepped) {
      ro.start = p.to_search(std::clamp(start[0], p.lower, p.upper));
      ro.exponent = p.response_exponent;
    }
    const RootSearchResult res = find_root(ro, [&](const std::vector<double>& us) {
      std::vector<std::vector<double>> xs;
      for (double u : us) xs.push_back({p.from_search(u)});
      const std::vector<TrialResult> rs = run_batch(xs);
      std::vector<RootSample> samples;
      for (std::size_t i = 0; i < rs.size(); ++i) {
        RootSample s{.u = us[i]};
        if (has_strength(rs[i]) && *trial_qu(rs[i]) > 0) {
          s.kind = RootSample::Kind::Value;
          s.f = std::log(*trial_qu(rs[i]) / *spec.target_qu);
        } else {
          s.kind = rs[i].collapsed() || (has_strength(rs[i]) && *trial_qu(rs[i]) <= 0)
                       ? RootSample::Kind::BelowTarget
                       : RootSample::Kind::Unknown;
        }
        samples.push_back(s);
      }
      return samples;
    });
    out.converged = res.status == RootStatus::Converged;
    out.message = res.message;
  } else {
    const std::size_t n = spec.free.size();
    std::vector<double> z0(n);
    for (std::size_t i = 0; i < n; ++i) {
      const FreeParameter& p = spec.free[i];
      const double v = std::clamp(start[i], p.lower, p.upper);
      z0[i] = (p.to_search(v) - p.to_search(p.lower)) / (p.to_search(p.upper) - p.to_search(p.lower));
    }
    out.method = "NLopt " + spec.optimizer + " on the objective";
    const MinimiseResult res = minimise(
        MinimiseOptions{.algorithm = spec.optimizer, .start = z0, .max_evaluations = spec.max_trials},
        [&](const std::vector<double>& z, bool& stop) {
          std::vector<double> x(n);
          for (std::size_t i = 0; i < n; ++i) {
            const FreeParameter& p = spec.free[i];
            const double lo = p.to_search(p.lower), hi = p.to_search(p.upper);
            x[i] = std::clamp(p.from_search(lo + std::clamp(z[i], 0.0, 1.0) * (hi - lo)), p.lower, p.upper);
          }
          run_batch({x});
          stop = scores.back().met;
          return scores.back().objective;
        });
    out.converged = res.stopped_by_objective;
    if (!out.converged)
      out.message = res.evaluations >= spec.max_trials
                        ? "the trial budget (max_trials) ran out before the target was met"
                        : fmt::format(
                              "NLopt stopped ({}) without meeting the target: no point in the bounds "
                              "came closer",
                              res.nlopt_result);
  }
  return out;
}

}  // namespace mpsoil::calibration
