// The consistent scheme's pressure update with the inertial Schur
// complement (solver/consistent/inertial_schur.hpp): a deep fluid that
// starts from rest gets its hydrostatic pressure within a few updates of
// the first step, where the penalty alone needed hundreds (the 2-D column
// failed after 40 with its divergence at 0.114 of the shear rate).
#include <gtest/gtest.h>

#include <string>

#include "scenario/loader.hpp"
#include "simulation/simulation.hpp"

using namespace mpsoil;

namespace {

struct FirstStep {
  StepReport report;
  double floor_force = 0.0;  // upward force of the fluid on the tank, pressure part
  double weight = 0.0;
};

Scenario consistent_column(const std::string& file, bool inertial_pressure = true) {
  return load_scenario_file(
      std::string(MPSOIL_SOURCE_DIR "/examples/") + file,
      {"solver.scheme=consistent", "simulation.end_time=0.01",
       inertial_pressure ? "consistent.inertial_pressure=true" : "consistent.inertial_pressure=false"});
}

FirstStep first_step(const std::string& file, double area, double height) {
  const Scenario sc = consistent_column(file);
  Simulation sim(sc, {});
  FirstStep out;
  out.report = sim.step();
  const auto d = static_cast<std::size_t>(sc.dimension);
  out.floor_force = -sim.body_forces()[1].pressure[d - 1];  // body 1: the tank
  out.weight = 1000.0 * 9.81 * height * area;
  return out;
}

}  // namespace

TEST(InertialSchur, WaterColumnFromRestConvergesInTheFirstStep2D) {
  const FirstStep s = first_step("hydrostatic_2d.toml", 0.2, 0.4);
  EXPECT_TRUE(s.report.pressure.converged);
  EXPECT_TRUE(s.report.viscosity.converged);
  EXPECT_LE(s.report.pressure.iterations, 3);
  // After one step from rest the fluid barely moves: the floor carries its
  // weight. 2 %: the tolerance of the hydrostatic records.
  EXPECT_NEAR(s.floor_force / s.weight, 1.0, 0.02) << s.floor_force << " vs " << s.weight;
}

TEST(InertialSchur, WaterColumnFromRestConvergesInTheFirstStep3D) {
  const FirstStep s = first_step("hydrostatic_3d.toml", 0.1 * 0.1, 0.2);
  EXPECT_TRUE(s.report.pressure.converged);
  EXPECT_LE(s.report.pressure.iterations, 3);
  EXPECT_NEAR(s.floor_force / s.weight, 1.0, 0.02) << s.floor_force << " vs " << s.weight;
}

TEST(InertialSchur, WithoutItThePenaltyAloneDoesNotConvergeInTheFirstStep) {
  // The same column with the correction switched off: the smooth pressure
  // mode contracts by about 1 - kappa (l0/H)^2 per update, and 40 updates
  // (the default limit) leave the divergence far above its tolerance.
  const Scenario sc = consistent_column("hydrostatic_2d.toml", false);
  Simulation sim(sc, {});
  EXPECT_THROW(sim.step(), NumericalFault);
}
