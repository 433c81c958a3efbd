// Whether and where a UCT specimen yielded (lab/uct/uct_run.hpp,
// yield_record and yield_sentence), from the rows of its curve.
#include <gtest/gtest.h>

#include "lab/uct/uct_run.hpp"

using namespace mpsoil::uct;

namespace {

UctRow row(double strain, double fluid_fraction) {
  UctRow r;
  r.strain = strain;
  r.fluid_fraction = fluid_fraction;
  return r;
}

}  // namespace

TEST(UctYield, TheFirstYieldedRowAndTheLargestFractionAreFound) {
  UctOutcome o;
  o.rows = {row(0.0, 0.0), row(0.001, 0.0), row(0.002, 0.25), row(0.003, 0.75), row(0.004, 0.5)};
  const YieldRecord y = yield_record(o.rows);
  ASSERT_TRUE(y.yielded());
  EXPECT_DOUBLE_EQ(*y.strain_at_first_yield, 0.002);
  EXPECT_DOUBLE_EQ(y.max_fluid_fraction, 0.75);
  EXPECT_EQ(yield_sentence(o), "first yield at strain 0.20 %, largest fluid fraction 75.0 %");
}

TEST(UctYield, ACurveEndingAtTheFifteenPercentRuleWithoutYieldSaysSo) {
  UctOutcome o;
  o.rows = {row(0.0, 0.0), row(0.075, 0.0), row(0.15, 0.0)};
  o.strength = Strength{};
  o.strength->qu = 54e3;
  o.strength->strain_at_qu = 0.15;
  o.strength->peak_found = false;
  EXPECT_FALSE(yield_record(o.rows).yielded());
  EXPECT_EQ(yield_record(o.rows).max_fluid_fraction, 0.0);
  EXPECT_EQ(yield_sentence(o), "no failure: the specimen did not yield; q_u is the stress at 15.00 % strain");
}
