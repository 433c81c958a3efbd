// Joint calibration (issue 35 item 4): the least-squares fit against models
// whose answer is known, the statistics against the textbook formulas for a
// straight line, and the input checks of [[calibrate.targets]], each of
// which must fail before any simulation.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "lab/calibration/calibration_spec.hpp"
#include "lab/calibration/fit_statistics.hpp"
#include "lab/calibration/joint_calibration.hpp"
#include "lab/calibration/least_squares.hpp"

namespace mpsoil::calibration {
namespace {

namespace fs = std::filesystem;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Evaluates every vector of a batch with `f`, counting the evaluations.
BatchEvaluator counting(int& count, const std::function<VectorXd(const VectorXd&)>& f) {
  return [&count, f](const std::vector<VectorXd>& us) {
    std::vector<Residuals> out;
    for (const VectorXd& u : us) out.emplace_back(f(u)), ++count;
    return out;
  };
}

TEST(LeastSquares, PowerLawsInLogCoordinatesConvergeWithinTheBudget) {
  // Two "tests" of two parameters, each result a power law of them (the
  // way q_u follows eta_p and tau_y): a = x^1 y^0.2, b = x^0.1 y^1, with
  // u = (ln x, ln y). Truth x = 3, y = 0.5; start a factor 2-3 away.
  const double x0 = 3, y0 = 0.5, sigma = 0.01;
  const auto model = [](double x, double y) {
    return VectorXd{{x * std::pow(y, 0.2), std::pow(x, 0.1) * y}};
  };
  const VectorXd measured = model(x0, y0);
  int count = 0;
  const LeastSquaresResult r =
      least_squares(LeastSquaresOptions{.start = {std::log(1.0), std::log(1.5)},
                                        .lower = {std::log(0.01), std::log(0.01)},
                                        .upper = {std::log(100.0), std::log(100.0)},
                                        .max_evaluations = 12},
                    counting(count, [&](const VectorXd& u) {
                      return VectorXd((model(std::exp(u[0]), std::exp(u[1])) - measured) / sigma);
                    }));
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LE(count, 12);
  EXPECT_EQ(count, static_cast<int>(r.evaluated.size()));
  EXPECT_NEAR(std::exp(r.best[0]), x0, 0.01 * x0);
  EXPECT_NEAR(std::exp(r.best[1]), y0, 0.01 * y0);
  EXPECT_TRUE(r.jacobian_at_best);
  EXPECT_EQ(r.jacobian_evaluations, 4);  // at the start and at the fit, 2 each
}

TEST(LeastSquares, AParameterNoResultDependsOnStaysWhereItStarted) {
  int count = 0;
  const LeastSquaresResult r = least_squares(
      LeastSquaresOptions{.start = {0.0, 2.0}, .lower = {-5, -5}, .upper = {5, 5}, .max_evaluations = 10},
      counting(count, [](const VectorXd& u) { return VectorXd{{(u[0] - 1.0) / 0.1}}; }));
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.best[0], 1.0, 0.01);  // 0.1 sigma: what the chi-square criterion resolves
  EXPECT_DOUBLE_EQ(r.best[1], 2.0);
  EXPECT_EQ(r.jacobian(0, 1), 0.0);
}

TEST(LeastSquares, ABudgetTooSmallToStepIsReportedNotHidden) {
  int count = 0;
  const LeastSquaresResult r = least_squares(
      LeastSquaresOptions{.start = {0.0}, .lower = {-5}, .upper = {5}, .max_evaluations = 2},
      counting(count, [](const VectorXd& u) { return VectorXd{{(std::exp(u[0]) - 3.0) / 0.01}}; }));
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("budget"), std::string::npos) << r.message;
  EXPECT_LE(count, 2);
}

TEST(FitStatistics, AStraightLineGivesTheTextbookCovariance) {
  // y = a + b t with unit uncertainties: cov = (X^T X)^-1 exactly, for the
  // linear model, whatever the residuals when they are within the
  // uncertainties (reduced chi-square below 1 is not used to narrow).
  const VectorXd t{{0.0, 1.0, 2.0, 3.0, 4.0}};
  MatrixXd x(5, 2);
  x.col(0).setOnes();
  x.col(1) = t;
  const VectorXd r{{0.1, -0.2, 0.05, 0.1, -0.05}};
  const FitStatistics s = fit_statistics(x, r, {false, false}, VectorXd{{10.0, 2.0}},
                                         VectorXd{{-100.0, -100.0}}, VectorXd{{100.0, 100.0}});
  const MatrixXd exact = (x.transpose() * x).inverse();
  EXPECT_NEAR(s.covariance(0, 0), exact(0, 0), 1e-12);
  EXPECT_NEAR(s.covariance(0, 1), exact(0, 1), 1e-12);
  EXPECT_NEAR(s.covariance(1, 1), exact(1, 1), 1e-12);
  EXPECT_NEAR(s.params[1].half_width_95, 1.959963984540054 * std::sqrt(exact(1, 1)), 1e-12);
  EXPECT_NEAR(s.correlation(0, 1), exact(0, 1) / std::sqrt(exact(0, 0) * exact(1, 1)), 1e-12);
  EXPECT_DOUBLE_EQ(s.scale, 1.0);
  EXPECT_EQ(s.params[0].determination, Determination::Determined);  // +-0.85 of 10
  EXPECT_TRUE(s.null_directions.empty());
}

TEST(FitStatistics, DataThatScatterMoreThanTheirUncertaintiesWidenTheIntervals) {
  MatrixXd x(4, 1);
  x << 1, 1, 1, 1;
  const VectorXd r{{3.0, -3.0, 3.0, -3.0}};  // chi^2 = 36 over 3 degrees of freedom
  const FitStatistics s = fit_statistics(x, r, {false}, VectorXd{{1.0}}, VectorXd{{-10.0}}, VectorXd{{10.0}});
  EXPECT_DOUBLE_EQ(s.reduced_chi_square, 12.0);
  EXPECT_NEAR(s.covariance(0, 0), 12.0 / 4.0, 1e-12);
}

TEST(FitStatistics, WhatNoTargetSeesIsLimitedByTheBoundsAloneAndTheCombinationThatIsSeenIsNamed) {
  // The paper's UCT: q_u responds to ln eta_p - ln C_y (eta_r) and not to
  // tau_y at all. The box: ln tau_y in [-1, 2] around 0, the others [-3, 3].
  MatrixXd j(1, 3);
  j << 0.0, 50.0, -50.0;
  const VectorXd lower{{-1.0, -3.0, -3.0}}, upper{{2.0, 3.0, 3.0}};
  const FitStatistics s =
      fit_statistics(j, VectorXd{{0.1}}, {true, true, true}, VectorXd::Zero(3), lower, upper);
  for (const ParameterStatistics& p : s.params) EXPECT_EQ(p.determination, Determination::NotDetermined);
  EXPECT_EQ(s.params[0].sensitivity, 0.0);
  // tau_y: the larger side of the box, 2, is its 95 % half-width, and none of it is seen.
  EXPECT_NEAR(s.params[0].half_width_95, 2.0, 1e-9);
  EXPECT_NEAR(s.params[0].unseen_share, 1.0, 1e-12);
  EXPECT_GT(s.params[1].unseen_share, 0.99);
  ASSERT_EQ(s.null_directions.size(), 2u);
  ASSERT_EQ(s.determined_directions.size(), 1u);
  const VectorXd d = s.determined_directions[0];
  EXPECT_NEAR(std::abs(d[1]), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(d[1], -d[2], 1e-9);
  EXPECT_NEAR(s.determined_half_width_95[0], 1.959963984540054 / (50.0 * std::sqrt(2.0)), 1e-9);
  // Along the unseen eta_p + C_y direction the two move together.
  EXPECT_GT(s.correlation(1, 2), 0.99);
}

TEST(FitStatistics, ParametersSeenOnlyWeaklyAreSaidToBe) {
  // One parameter determined to +-10 %, one to a factor 2, one to a factor 20.
  MatrixXd j = MatrixXd::Zero(3, 3);
  j(0, 0) = 1.96 / 0.1;
  j(1, 1) = 1.96 / std::log(2.0);
  j(2, 2) = 1.96 / std::log(20.0);
  const FitStatistics s = fit_statistics(j, VectorXd::Zero(3), {true, true, true}, VectorXd::Zero(3),
                                         VectorXd::Constant(3, -10.0), VectorXd::Constant(3, 10.0));
  EXPECT_EQ(s.params[0].determination, Determination::Determined);
  EXPECT_EQ(s.params[1].determination, Determination::Weak);
  EXPECT_EQ(s.params[2].determination, Determination::NotDetermined);
  EXPECT_TRUE(std::isfinite(s.params[2].half_width_95));
}

// ---- [[calibrate.targets]]: refused before any simulation ----

class JointInput : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("mpsoil_joint_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
    std::ofstream(dir / "curve.csv") << "strain [%],stress [kPa]\n1,60\n2,62\n3,63\n";
  }
  void TearDown() override { fs::remove_all(dir); }
  CalibrationSpec load(const std::string& calibrate) {
    std::ofstream(dir / "joint.toml") << "[uct]\ndimension = 2\n\n[calibrate]\n" << calibrate;
    return read_calibration_spec(trials::read_study_input(dir / "joint.toml", {}, "calibrate"));
  }
  std::string error_of(const std::string& calibrate) {
    try {
      load(calibrate);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
};

const char* kTwoTargets = R"(free = ["yield_stress", "plastic_viscosity", "yield_parameter"]
[[calibrate.targets]]
name = "slow"
curve = "curve.csv"
uncertainty = "1 kPa"
[[calibrate.targets]]
name = "fast q_u"
set = { strain_rate = "20 %/min" }
result = "q_u"
value = "122 kPa"
[[calibrate.targets]]
name = "fast eps_f"
set = { strain_rate = "20 %/min" }
result = "eps_f"
value = "0.5 %"
uncertainty = "0.1 %"
)";

TEST_F(JointInput, TargetsWithUnitsAndSharedRuns) {
  const CalibrationSpec s = load(kTwoTargets);
  ASSERT_TRUE(s.joint());
  ASSERT_EQ(s.targets.size(), 3u);
  EXPECT_FALSE(s.fixed_yield_stress);  // the paper's method has no meaning here
  EXPECT_EQ(s.targets[0].curve.size(), 3u);
  EXPECT_DOUBLE_EQ(s.targets[0].uncertainty, 1e3);
  EXPECT_DOUBLE_EQ(s.targets[1].value, 122e3);
  EXPECT_DOUBLE_EQ(s.targets[1].uncertainty, 0.02 * 122e3);  // the default: 2 % of the value
  EXPECT_DOUBLE_EQ(s.targets[2].value, 0.005);
  EXPECT_DOUBLE_EQ(s.targets[2].uncertainty, 0.001);  // a strain's % is absolute
  const std::vector<RunGroup> groups = run_groups(s.targets);
  ASSERT_EQ(groups.size(), 2u);  // the two fast targets share one UCT
  EXPECT_EQ(groups[1].targets, (std::vector<int>{1, 2}));
  EXPECT_EQ(s.max_trials, 20);  // the default budget of a joint fit
  EXPECT_EQ(minimum_joint_trials(s), 16);
}

TEST_F(JointInput, OneJointCalibrationPerForEachValue) {
  const CalibrationSpec s =
      load(std::string(kTwoTargets) + "[calibrate.for_each]\nparticle_spacing = [\"3 mm\", \"4 mm\"]\n");
  ASSERT_TRUE(s.for_each);
  EXPECT_EQ(s.for_each->values.size(), 2u);
  EXPECT_EQ(s.targets.size(), 3u);
}

TEST_F(JointInput, BadTargetsAreRefusedWithFileLineAndKey) {
  const auto refused = [&](const std::string& text, const std::string& expected) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find(expected), std::string::npos) << e;
  };
  const std::string head = "free = [\"yield_stress\"]\n[[calibrate.targets]]\n";
  refused(head + "result = \"qu\"\nvalue = \"60 kPa\"\n", "did you mean 'q_u'");
  refused(head + "result = \"q_u\"\nvalue = \"60\"\n", "has no unit");
  refused(head + "result = \"q_u\"\nvalue = \"60 mm\"\n", "pressure");
  refused(head + "result = \"q_u\"\n", "needs value");
  refused(head + "result = \"q_u\"\nvalue = \"60 kPa\"\ncurve = \"curve.csv\"\n", "not both");
  refused(head + "name = \"x\"\n", "either result");
  refused(head + "curve = \"missing.csv\"\n", "missing.csv");
  refused(head + "set = { strain_rat = \"2 %/min\" }\nresult = \"q_u\"\nvalue = \"60 kPa\"\n",
          "did you mean 'strain_rate'");
  refused(head + "set = { yield_stress = \"2 kPa\" }\nresult = \"q_u\"\nvalue = \"60 kPa\"\n", "is free");
  refused(head + "result = \"q_u\"\nvalue = \"60 kPa\"\nweight = 0\n", "weight");
  refused(head + "result = \"q_u\"\nvalue = \"60 kPa\"\nuncertainty = \"0 kPa\"\n",
          "uncertainty must be > 0");
  refused(head + "result = \"q_u\"\nvalue = \"60 kPa\"\nuncertanty = \"1 kPa\"\n",
          "did you mean 'uncertainty'");
  refused("target_strength = \"60 kPa\"\n" + head + "result = \"q_u\"\nvalue = \"60 kPa\"\n",
          "belongs to a calibration with one target");
  refused(
      "fix_yield_stress = true\nfree = [\"plastic_viscosity\"]\n[[calibrate.targets]]\nresult = \"q_u\"\n"
      "value = \"60 kPa\"\n",
      "fix_yield_stress");
  refused("max_trials = 3\n" + head + "result = \"q_u\"\nvalue = \"60 kPa\"\n", "below the 4 simulations");
  refused("free = [\"yield_stres\"]\n[[calibrate.targets]]\nresult = \"q_u\"\nvalue = \"60 kPa\"\n",
          "yield_stress");
  refused("free = [\"yield_stress\"]\ntargets = []\n", "targets is empty");
  refused(head +
              "set = { particle_spacing = \"2 mm\" }\nresult = \"q_u\"\nvalue = \"60 kPa\"\n"
              "[calibrate.for_each]\nparticle_spacing = [\"3 mm\", \"4 mm\"]\n",
          "which for_each varies");
  // file:line of the offending key
  const std::string e = error_of(head + "result = \"q_u\"\nvalue = \"60\"\n");
  EXPECT_NE(e.find("joint.toml:8"), std::string::npos) << e;
}

}  // namespace
}  // namespace mpsoil::calibration
