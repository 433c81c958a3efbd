// Tests of PressureStep (src/solver/classic/pressure_step.hpp) on the particles of a
// running 2-D dam break: where a carried-over pressure solve starts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mps/operators.hpp"
#include "scenario/loader.hpp"
#include "simulation/simulation.hpp"
#include "solver/classic/classic_scheme.hpp"

using namespace mpsoil;

namespace {

// The example dam break at l0 = 6.25 mm (some 4,000 pressure rows, so the
// AMG has a coarse level), 30 steps in: the pressure field has formed, and
// the solution has negative values that the default clamp sets to zero.
struct RunningDamBreak {
  Scenario sc;
  ClassicSettings classic;
  Simulation sim;
  RunningDamBreak()
      : sc(load_scenario_file(MPSOIL_SOURCE_DIR "/examples/dam_break_2d.toml",
                              {"simulation.particle_spacing=6.25mm", "pressure.preconditioner=amg"})),
        classic(read_classic_settings(sc.sections, sc.spacing)),
        sim(sc, {}) {
    for (int k = 0; k < 30; ++k) sim.step();
  }
  // The particles at the end of the last step, with their number density
  // (the list is the one built at these positions).
  ParticleSet particles() const {
    ParticleSet ps = sim.state().particles;
    number_density(ps, sim.neighbors(), sim.constants().r_nd, ps.number_density);
    return ps;
  }
};

}  // namespace

TEST(PressureStep, CarriedOverSolveStartsFromTheUnclampedSolution) {
  RunningDamBreak run;
  ASSERT_TRUE(run.classic.pressure.clamp_negative);
  const double dt = run.sim.state().dt;
  const LinearSolveSettings s = pressure_solve_settings(run.classic.pressure, run.sc.dimension);
  ASSERT_EQ(s.preconditioner, linear::Preconditioner::amg);
  ASSERT_GT(s.max_setup_reuse, 0);

  // The same system solved without the clamp has negative values: what the
  // clamp throws away is not nothing.
  {
    ParticleSet raw = run.particles();
    PressureSettings keep = run.classic.pressure;
    keep.clamp_negative = false;
    PressureStep step;
    ASSERT_TRUE(
        step.solve(raw, run.sim.neighbors(), run.sim.properties(), run.sim.constants(), keep, dt, dt, s)
            .converged);
    ASSERT_TRUE(std::any_of(raw.pressure.begin(), raw.pressure.end(), [](double p) { return p < 0.0; }));
  }

  ParticleSet ps = run.particles();
  PressureStep step;
  ASSERT_TRUE(step.next_solve_is_fresh(s));  // no set-up yet
  const SolveStats first = step.solve(ps, run.sim.neighbors(), run.sim.properties(), run.sim.constants(),
                                      run.classic.pressure, dt, dt, s);
  ASSERT_TRUE(first.converged);
  ASSERT_GT(first.iterations, 0);
  // The next solve of the same system carries the hierarchy over, so it
  // starts from the last solution itself, which already meets the
  // tolerance: no iteration. Starting from the clamped ps.pressure it would
  // need some (shown below with a fresh step, which must start there).
  ASSERT_FALSE(step.next_solve_is_fresh(s));
  ParticleSet again = ps;  // the clamped pressures
  const SolveStats carried = step.solve(ps, run.sim.neighbors(), run.sim.properties(), run.sim.constants(),
                                        run.classic.pressure, dt, dt, s);
  EXPECT_TRUE(carried.converged);
  EXPECT_EQ(carried.iterations, 0);

  PressureStep fresh;
  const SolveStats from_clamped = fresh.solve(again, run.sim.neighbors(), run.sim.properties(),
                                              run.sim.constants(), run.classic.pressure, dt, dt, s);
  EXPECT_TRUE(from_clamped.converged);
  EXPECT_GT(from_clamped.iterations, 0);
}

// The density term's stiffness step (pressure.density_step_factor): with
// the fluid at rest the divergence of u* is zero, so a stiffness step
// three times dt divides the whole source, and with it the pressure, by
// nine (the same matrix without the compressibility, which scales with dt).
TEST(PressureStep, DensityTermTakesTheStiffnessOfItsOwnStep) {
  RunningDamBreak run;
  const double dt = run.sim.state().dt;
  LinearSolveSettings s = pressure_solve_settings(run.classic.pressure, run.sc.dimension);
  s.tolerance = 1e-12;  // so the comparisons below see the source, not the solver
  PressureSettings settings = run.classic.pressure;
  settings.clamp_negative = false;
  settings.compressibility = 0.0;
  ParticleSet at_rest = run.particles();
  std::fill(at_rest.vx.begin(), at_rest.vx.end(), 0.0);
  std::fill(at_rest.vy.begin(), at_rest.vy.end(), 0.0);
  const auto solve = [&](ParticleSet ps, const PressureSettings& p, double density_dt) {
    PressureStep step;
    EXPECT_TRUE(
        step.solve(ps, run.sim.neighbors(), run.sim.properties(), run.sim.constants(), p, dt, density_dt, s)
            .converged);
    return ps.pressure;
  };
  const std::vector<double> classic = solve(at_rest, settings, dt), slow = solve(at_rest, settings, 3 * dt);
  double norm = 0.0, diff = 0.0;
  for (std::size_t i = 0; i < classic.size(); ++i) {
    norm = std::max(norm, std::abs(classic[i]));
    diff = std::max(diff, std::abs(slow[i] - classic[i] / 9.0));
  }
  ASSERT_GT(norm, 100.0);        // Pa: the column's weight
  EXPECT_LT(diff, 1e-6 * norm);  // against 8/9 of it, were dt_s ignored

  // Moving particles: as the stiffness step grows without bound the
  // density source keeps only its divergence part, relaxation times the
  // mixed source's with no density term, rho/dt div u*.
  const ParticleSet moving = run.particles();
  PressureSettings divergence_only = settings;
  divergence_only.source = PressureSource::Mixed;
  divergence_only.mixed_weight = 0.0;
  const std::vector<double> far = solve(moving, settings, 1e6 * dt),
                            mixed = solve(moving, divergence_only, dt);
  norm = diff = 0.0;
  for (std::size_t i = 0; i < far.size(); ++i) {
    norm = std::max(norm, std::abs(settings.relaxation * mixed[i]));
    diff = std::max(diff, std::abs(far[i] - settings.relaxation * mixed[i]));
  }
  ASSERT_GT(norm, 1.0);
  EXPECT_LT(diff, 1e-5 * norm);
}
