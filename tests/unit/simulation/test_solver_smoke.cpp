// Smoke tests of the semi-implicit solver on examples/dam_break_2d.toml, the
// 2-D dam break of the reference MPS code (column 0.25 m x 0.5 m in a 1.0 m
// tank, l0 = 25 mm, dt = 1 ms). They pin what must hold for any correct run; the quantitative
// verification cases (hydrostatic, Poiseuille, Couette, Martin & Moyce) live
// in their own tests.
#include <gtest/gtest.h>

#include <cmath>

#include "scenario/loader.hpp"
#include "simulation/simulation.hpp"

using namespace mpsoil;

namespace {
// The shipped example, shortened: the test also keeps the example working.
Scenario dam_break(std::vector<std::string> overrides) {
  overrides.push_back("simulation.end_time=0.3");
  return load_scenario_file(MPSOIL_SOURCE_DIR "/examples/dam_break_2d.toml", overrides);
}
}  // namespace

TEST(SolverSmoke, DamBreakStaysInTheTankAndKeepsItsDensity) {
  const Scenario sc = dam_break({});
  Simulation sim(sc, {});
  const std::size_t fluid0 = sim.state().particles.count(ParticleRole::Fluid);
  while (sim.state().time < sc.end_time - 1e-12) sim.step();
  const ParticleSet& ps = sim.state().particles;
  EXPECT_EQ(ps.count(ParticleRole::Fluid), fluid0);
  double front = 0.0, n_sum = 0.0;
  std::size_t n_count = 0;
  const std::vector<std::uint8_t> surface = sim.free_surface();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] != ParticleRole::Fluid) continue;
    // Inside the tank: walls hold the fluid (a lattice spacing of slack).
    EXPECT_GT(ps.x[i], -sc.spacing) << "id " << ps.id[i];
    EXPECT_LT(ps.x[i], 1.0 + sc.spacing) << "id " << ps.id[i];
    EXPECT_GT(ps.y[i], -sc.spacing) << "id " << ps.id[i];
    front = std::max(front, ps.x[i]);
    if (!surface[i]) {
      n_sum += ps.number_density[i];
      ++n_count;
    }
  }
  // The surge has left the column (Martin & Moyce: Z = x/a ~ 2.4 at T = t sqrt(2g/a) = 2.66)
  // but has not reached the far wall yet.
  EXPECT_GT(front, 0.4);
  EXPECT_LT(front, 1.0);
  // Incompressibility: interior particles keep n close to n0.
  ASSERT_GT(n_count, 0u);
  const double n_ratio = n_sum / double(n_count) / sim.constants().n0_nd;
  EXPECT_NEAR(n_ratio, 1.0, 0.03);
  std::printf("dam break at t = 0.3 s: front x = %.3f m, interior n/n0 = %.4f\n", front, n_ratio);
}

TEST(SolverSmoke, FluidAtRestWithoutGravityStaysAtRest) {
  Scenario sc = dam_break({"simulation.gravity=[0, 0]"});
  sc.end_time = 0.05;
  Simulation sim(sc, {});
  while (sim.state().time < sc.end_time - 1e-12) sim.step();
  // Only round-off drives it: the number density of the lattice equals n0
  // up to the order of summation.
  EXPECT_LT(sim.last_report().max_speed, 1e-12);
  double p_max = 0.0;
  for (double p : sim.state().particles.pressure) p_max = std::max(p_max, std::abs(p));
  EXPECT_LT(p_max, 1e-3);  // [Pa]; the hydrostatic scale of this tank is 5e3 Pa
}
