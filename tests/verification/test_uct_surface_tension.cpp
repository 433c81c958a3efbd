// The paper's claim (§4.2, §5): for the soil, surface tension is
// negligible — the UCT with the ground's sigma = 0.002 N/m gives the same
// strength as without. Checked on the built-in paper UCT (3 mm, consistent
// scheme): q_u with [surface_tension] enabled against disabled, within 1 %.
// (Named Verification*: two whole UCTs, left out of the sanitizer run.)
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "lab/uct/uct_run.hpp"
#include "lab/uct/uct_spec.hpp"
#include "verification_record.hpp"

using namespace mpsoil;
using namespace mpsoil::uct;

TEST(VerificationUctSurfaceTension, PaperClaimStrengthUnchanged) {
  const UctCase without = load_uct(std::nullopt, {});
  const UctCase with = load_uct(std::nullopt, {"surface_tension.enabled=true"});
  ASSERT_TRUE(with.scenario.surface_tension.enabled);
  double sigma = 0.0;
  for (const auto& m : with.scenario.materials) sigma = std::max(sigma, m.surface_tension);
  ASSERT_GT(sigma, 0.0) << "the paper's ground carries a surface tension";

  const UctOutcome a = run_uct(without, UctRunOptions{});
  const UctOutcome b = run_uct(with, UctRunOptions{});
  ASSERT_TRUE(a.strength && b.strength);
  const double qa = a.strength->qu, qb = b.strength->qu;
  const double change = qb / qa - 1.0;
  const double tol = 0.01;
  mpsoil::testing::record_verification(
      "uct_surface_tension",
      {{"title", "UCT with and without the ground's surface tension (paper §4.2, §5)"},
       {"quantity", "q_u of the built-in paper UCT (3 mm, consistent scheme)"},
       {"measured", fmt::format("{:.6g} Pa with sigma = {} N/m, {:.6g} Pa without", qb, sigma, qa)},
       {"reference", "paper: surface tension negligible for the soil"},
       {"error", fmt::format("{:+.4f} %", 100 * change)},
       {"tolerance", "1 %"},
       {"passed", std::abs(change) <= tol},
       {"notes", fmt::format("Both runs: mpsoil uct (built-in default), the second with --set "
                             "surface_tension.enabled=true; eps_f {:.4g} % and {:.4g} %, {} and {} steps.",
                             100 * a.strength->strain_at_qu, 100 * b.strength->strain_at_qu, a.rows.size(),
                             b.rows.size())}});
  EXPECT_NEAR(change, 0.0, tol);
}
