#include "lab/calibration/joint_calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace mpsoil::calibration {

using Eigen::VectorXd;

std::vector<RunGroup> run_groups(const std::vector<JointTarget>& targets) {
  std::vector<RunGroup> groups;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    RunGroup* g = nullptr;
    for (RunGroup& e : groups)
      if (e.settings == targets[i].settings) g = &e;
    if (!g) {
      RunGroup n{.settings = targets[i].settings};
      for (const trials::Setting& s : n.settings)
        n.label += fmt::format("{}{} = {}", n.label.empty() ? "" : ", ", s.path.substr(s.path.find('.') + 1),
                               s.value);
      if (n.label.empty()) n.label = "the base test";
      groups.push_back(std::move(n));
      g = &groups.back();
    }
    g->targets.push_back(static_cast<int>(i));
  }
  return groups;
}

double joint_coordinate(const FreeParameter& p, double value) {
  return p.log_scale ? std::log(value) : value / (p.upper - p.lower);
}
double joint_value(const FreeParameter& p, double coordinate) {
  return p.log_scale ? std::exp(coordinate) : coordinate * (p.upper - p.lower);
}

int JointOutcome::simulations() const {
  int n = 0;
  for (const auto& t : trials) n += static_cast<int>(t.size());
  return n;
}

int minimum_joint_trials(const CalibrationSpec& spec) {
  const int n = static_cast<int>(spec.free.size());
  return (2 * n + 2) * static_cast<int>(run_groups(spec.targets).size());
}

std::vector<trials::Setting> joint_trial_settings(const CalibrationSpec& spec, const RunGroup& g,
                                                  const std::vector<double>& x) {
  std::vector<trials::Setting> s = spec.extra_settings;
  s.insert(s.end(), g.settings.begin(), g.settings.end());
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    s.push_back({spec.free[i].setting_path(), trials::exact_text(x[i])});
  return s;
}

JointOutcome calibrate_jointly(const CalibrationSpec& spec, const std::vector<double>& start,
                               trials::TrialExecutor& executor, const std::filesystem::path& study_dir) {
  JointOutcome out;
  out.groups = run_groups(spec.targets);
  const std::size_t n = spec.free.size(), groups = out.groups.size();
  // The budget counts simulations; an evaluation costs one per group.
  LeastSquaresOptions opt{.step = spec.difference_step,
                          .step_tolerance = spec.step_tolerance,
                          .max_evaluations = spec.max_trials / static_cast<int>(groups)};
  for (std::size_t k = 0; k < n; ++k) {
    const FreeParameter& p = spec.free[k];
    opt.start.push_back(joint_coordinate(p, std::clamp(start[k], p.lower, p.upper)));
    opt.lower.push_back(joint_coordinate(p, p.lower));
    opt.upper.push_back(joint_coordinate(p, p.upper));
  }

  const BatchEvaluator evaluate = [&](const std::vector<VectorXd>& us) {
    // Every evaluation's simulations in one batch, so they run at once.
    std::vector<trials::TrialRequest> batch;
    for (const VectorXd& u : us) {
      std::vector<double> x(n);
      for (std::size_t k = 0; k < n; ++k)
        x[k] = std::clamp(joint_value(spec.free[k], u[static_cast<Eigen::Index>(k)]), spec.free[k].lower,
                          spec.free[k].upper);
      out.values.push_back(x);
      for (const RunGroup& g : out.groups) batch.push_back({joint_trial_settings(spec, g, x)});
    }
    const std::vector<trials::TrialResult> results = executor.run(batch);
    std::vector<Residuals> residuals;
    for (std::size_t e = 0; e < us.size(); ++e) {
      const std::vector<trials::TrialResult> runs(results.begin() + static_cast<long>(e * groups),
                                                  results.begin() + static_cast<long>((e + 1) * groups));
      out.trials.push_back(runs);
      std::vector<VectorXd> parts(spec.targets.size());
      bool complete = true;
      for (std::size_t g = 0; g < groups; ++g) {
        uct::Curve curve;
        for (int t : out.groups[g].targets) {
          const JointTarget& target = spec.targets[static_cast<std::size_t>(t)];
          if (!target.result && curve.empty())
            curve = trials::read_trial_curve(study_dir / runs[g].out_dir, spec.test->curve);
          const std::optional<VectorXd> r = target_residuals(target, runs[g], curve);
          if (!r)
            complete = false;
          else
            parts[static_cast<std::size_t>(t)] = *r;
        }
      }
      if (!complete) {
        residuals.emplace_back(std::nullopt);
        continue;
      }
      Eigen::Index m = 0;
      for (const VectorXd& p : parts) m += p.size();
      VectorXd all(m);
      m = 0;
      for (const VectorXd& p : parts) all.segment(m, p.size()) = p, m += p.size();
      residuals.emplace_back(std::move(all));
    }
    return residuals;
  };

  out.fit = least_squares(opt, evaluate);
  out.best = out.fit.best_evaluation;
  out.converged = out.fit.converged;
  out.message = out.fit.message;
  out.fitted = out.values[static_cast<std::size_t>(out.best)];

  std::vector<bool> log_scale;
  VectorXd coordinate(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    log_scale.push_back(spec.free[k].log_scale);
    coordinate[static_cast<Eigen::Index>(k)] = joint_coordinate(spec.free[k], out.fitted[k]);
  }
  const auto box = [&](const std::vector<double>& v) {
    return Eigen::Map<const VectorXd>(v.data(), v.size());
  };
  out.statistics = fit_statistics(out.fit.jacobian, out.fit.residuals, log_scale, coordinate, box(opt.lower),
                                  box(opt.upper));
  // The intervals, within the bounds (which the fit never leaves).
  for (std::size_t k = 0; k < n; ++k) {
    const double hw = out.statistics.params[k].half_width_95;
    const double c = coordinate[static_cast<Eigen::Index>(k)];
    out.lower_95.push_back(std::max(joint_value(spec.free[k], c - hw), spec.free[k].lower));
    out.upper_95.push_back(std::min(joint_value(spec.free[k], c + hw), spec.free[k].upper));
  }
  return out;
}

}  // namespace mpsoil::calibration
