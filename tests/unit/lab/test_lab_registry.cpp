// The lab tests as components (lab/lab_test.hpp) and the material
// parameters that studies may set and fit, taken from the models' own
// declarations (lab/material_overrides.hpp, lab/calibration/free_parameters.hpp).
#include <gtest/gtest.h>

#include <string>

#include "lab/calibration/free_parameters.hpp"
#include "lab/lab_test.hpp"
#include "lab/material_overrides.hpp"
#include "lab/trials/trial.hpp"
#include "lab/uct/uct_spec.hpp"
#include "lab/uct/uct_test.hpp"
#include "models/material_model.hpp"
#include "scenario/schema.hpp"

using namespace mpsoil;

TEST(LabRegistry, TheUctIsRegisteredWithItsResultsAndCurve) {
  const lab::LabTestInfo* uct = lab::find_lab_test("uct");
  ASSERT_NE(uct, nullptr);
  EXPECT_EQ(&uct->schema(), &uct::uct_schema());
  for (const char* key : {uct::kStrengthResult, uct::kFailureStrainResult, uct::kE50Result})
    EXPECT_NE(uct->find_result(key), nullptr) << key;
  EXPECT_EQ(uct->curve.file, "uct.csv");
  // The built-in input loads, and names the soil it tests.
  const lab::LabCase c = uct->load(uct->default_input(), uct->default_name, {"uct.dimension=2"});
  EXPECT_EQ(c.material, "ground");
  EXPECT_EQ(c.scenario.dimension, 2);
  EXPECT_EQ(lab::find_lab_test("slump"), nullptr);
}

TEST(LabRegistry, EveryRealModelParameterIsASectionKeyAndCalibratableWhenItHasAHint) {
  // A new model's parameters reach [uct] and the calibration without a
  // change in lab/: every real parameter is an override key of the test's
  // section, and those with a search hint are calibratable with its bounds.
  const params::Schema& section = uct::uct_schema();
  for (const ModelInfo& model : material_models())
    for (const params::ParamSpec& p : model.schema().params) {
      if (p.kind != params::Kind::Real) continue;
      const params::ParamSpec* key = section.find(p.key);
      ASSERT_NE(key, nullptr) << model.name << "." << p.key << " is not a [uct] key";
      EXPECT_FALSE(key->value.has_value()) << "an override has no default of its own: " << p.key;
      const calibration::Calibratable* c = calibration::find_calibratable(p.key, model.name);
      ASSERT_EQ(c != nullptr, p.search.has_value()) << p.key;
      if (c) {
        EXPECT_DOUBLE_EQ(c->lower, p.search->lower);
        EXPECT_DOUBLE_EQ(c->upper, p.search->upper);
        EXPECT_EQ(c->log_scale, p.search->log_scale);
      }
    }
  EXPECT_NE(calibration::find_calibratable("density"), nullptr);
  // The overrides set the soil: [uct] density is the material's.
  const uct::UctCase c =
      uct::load_uct(std::nullopt, {"uct.dimension=2", "uct.density=1172", "uct.yield_stress=30 kPa"});
  const MaterialSpec& soil = c.scenario.materials[c.scenario.bodies[0].material];
  EXPECT_DOUBLE_EQ(soil.density, 1172.0);
  EXPECT_DOUBLE_EQ(soil.model_params.real("yield_stress"), 30e3);
}

TEST(LabRegistry, TrialRecordsKeepTheirNamedResults) {
  trials::TrialResult r;
  r.index = 3;
  r.status = "completed";
  r.results = {{"qu_Pa", 54e3}, {"strain_at_qu", 0.15}};
  const nlohmann::json j = trials::to_json(r);
  EXPECT_DOUBLE_EQ(j.at("qu_Pa").get<double>(), 54e3);  // beside the record's keys, as summary.json has them
  const trials::TrialResult back = trials::trial_from_json(j);
  EXPECT_EQ(back.results, r.results);
  // A record of an earlier version: a trial without a strength wrote nulls.
  nlohmann::json old = j;
  old["qu_Pa"] = nullptr;
  old["E50_Pa"] = nullptr;
  EXPECT_EQ(trials::trial_from_json(old).results.count("qu_Pa"), 0u);
  EXPECT_TRUE(back.has_result("qu_Pa"));
  EXPECT_FALSE(back.has_result("E50_Pa"));
}
