// Progress for a person (issue 3 item 6): a message line, silenced by
// --quiet; and the message of a stop request that waits for a step a
// checkpoint resumes from bitwise.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <string>

#include "scenario/loader.hpp"
#include "simulation/progress.hpp"
#include "simulation/simulation.hpp"
#include "simulation/stop_request.hpp"

using namespace mpsoil;

namespace {

std::string written(std::FILE* f) {
  std::rewind(f);
  std::string text;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f)) text += buf;
  return text;
}

}  // namespace

TEST(Progress, NoteIsALineOfItsOwnAndQuietSilencesIt) {
  // What a Progress writes for a note and the closing line.
  const auto output = [](bool quiet) {
    std::FILE* f = std::tmpfile();
    if (!f) return std::string("(no temporary file)");
    Progress p(1.0, quiet, f);
    p.note("stop requested");
    p.finish(0.5, 7, "interrupted");
    const std::string text = written(f);
    std::fclose(f);
    return text;
  };
  EXPECT_EQ(output(false), "stop requested\ninterrupted: t = 0.5 s after 7 steps, wall time 00:00\n");
  EXPECT_EQ(output(true), "");
}

// A stop request that arrives while the pressure solve carries its AMG
// hierarchy over is carried out at the next step where the solve sets up
// afresh, at most preconditioner_reuse steps later.
TEST(Progress, StopRequestWaitsForAFreshPressureSetUp) {
  const int reuse = 3;
  const Scenario sc = load_scenario_file(
      MPSOIL_SOURCE_DIR "/examples/dam_break_2d.toml",
      {"simulation.end_time=0.1", "simulation.particle_spacing=3.65mm", "solver.scheme=classic",
       "pressure.preconditioner=amg", "pressure.preconditioner_reuse=" + std::to_string(reuse)});
  std::uint64_t requested_at = 0;
  SimulationOptions opt;
  opt.observer = [&](const Simulation& s) {
    // The first step after which the next solve carries the hierarchy over.
    if (requested_at == 0 && s.state().step >= 2 && !s.at_resumable_step()) {
      requested_at = s.state().step;
      request_stop(SIGTERM);
    }
    return true;
  };
  Simulation sim(sc, opt);
  const RunStatus status = sim.run();
  request_stop(0);
  ASSERT_NE(requested_at, 0u) << "no step carried the hierarchy over";
  EXPECT_EQ(status, RunStatus::Interrupted);
  EXPECT_EQ(sim.interrupt_signal(), SIGTERM);
  EXPECT_TRUE(sim.at_resumable_step());
  EXPECT_GT(sim.state().step, requested_at) << "stopped before a fresh set-up";
  EXPECT_LE(sim.state().step, requested_at + reuse);
}
