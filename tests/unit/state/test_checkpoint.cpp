// Checkpoints (src/state, issue 7 item 1): the file round-trips the whole
// state bit for bit, every kind of damage is refused, the store keeps the
// newest K and falls back past a damaged one, the outputs continue where a
// checkpoint left them, and a simulation resumed from a checkpoint is the
// uninterrupted one, step for step, in both schemes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/json_diff.hpp"
#include "output/atomic_file.hpp"
#include "output/csv_writer.hpp"
#include "output/frame_writer.hpp"
#include "scenario/loader.hpp"
#include "simulation/checkpointing.hpp"
#include "simulation/simulation.hpp"
#include "state/checkpoint_store.hpp"
#include "temp_dir.hpp"

using namespace mpsoil;
using mpsoil::testing::TempDir;
namespace fs = std::filesystem;

namespace {

SimulationState sample_state() {
  SimulationState s(3);
  for (int k = 0; k < 5; ++k)
    s.particles.add({0.1 * k, -0.2 * k, 1e-300 * k}, k % 2 ? ParticleRole::Wall : ParticleRole::Fluid, k % 3,
                    k % 2);
  s.particles.vx[2] = -0.0;
  s.particles.pressure[3] = 123.456e7;
  s.particles.shear_rate[4] = 1.0 / 3.0;
  s.time = 0.1 + 0.2;
  s.step = 12345678901ull;
  s.dt = 1e-3 / 7;
  s.body_displacement = {{0, 0, -0.001}, {1, 2, 3}};
  s.last_max_accel = 9.81;
  s.last_pressure_accel = 9.81 / 3;
  s.frames_written = 7;
  s.next_frame_time = 0.35;
  s.log_rows = 99;
  return s;
}

std::string bytes_of(const SimulationState& s) {
  return encode_checkpoint({.run_id = "run", .fingerprint = "fp", .input = "in"}, s,
                           {{"uct", std::string("\0\1\2", 3)}});
}

// The scenario's dam break, short, in the classic or the consistent scheme.
Scenario dam_break(const std::string& scheme) {
  return load_scenario_file(MPSOIL_SOURCE_DIR "/examples/dam_break_2d.toml",
                            {"simulation.end_time=0.1", "solver.scheme=" + scheme});
}

// Particles of two simulations that differ in id, position, velocity or
// pressure.
std::size_t differing_particles(const Simulation& p, const Simulation& q) {
  const ParticleSet &a = p.state().particles, &b = q.state().particles;
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.id[i] != b.id[i] || a.x[i] != b.x[i] || a.y[i] != b.y[i] || a.vx[i] != b.vx[i] ||
        a.vy[i] != b.vy[i] || a.pressure[i] != b.pressure[i])
      ++differing;
  return differing;
}

}  // namespace

TEST(Checkpoint, RoundTripIsBitExact) {
  const SimulationState s = sample_state();
  const Checkpoint c = decode_checkpoint(bytes_of(s), "test");
  EXPECT_EQ(c.identity.run_id, "run");
  EXPECT_EQ(c.identity.fingerprint, "fp");
  EXPECT_EQ(c.identity.input, "in");
  ASSERT_EQ(c.sections.size(), 1u);
  EXPECT_EQ(c.sections.at("uct"), std::string("\0\1\2", 3));
  // Encoding the decoded state again gives the same bytes: nothing lost.
  EXPECT_EQ(bytes_of(c.state), bytes_of(s));
  EXPECT_EQ(c.state.step, s.step);
  EXPECT_EQ(c.state.time, s.time);
  EXPECT_EQ(c.state.log_rows, 99u);
  EXPECT_TRUE(std::signbit(c.state.particles.vx[2]));
  EXPECT_EQ(c.state.particles.z[1], 1e-300);
  EXPECT_EQ(c.state.particles.role[1], ParticleRole::Wall);
  EXPECT_EQ(c.state.body_displacement[1][2], 3.0);
}

TEST(Checkpoint, DamageOfAnyKindIsRefused) {
  const std::string good = bytes_of(sample_state());
  auto refused = [](const std::string& bytes, const char* why) {
    try {
      decode_checkpoint(bytes, "ck");
      ADD_FAILURE() << "accepted: " << why;
    } catch (const RuntimeFailure& e) {
      EXPECT_NE(std::string(e.what()).find("ck: not a usable checkpoint"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused("", "does not start like");
  refused("MPSOILCK", "does not start like");
  refused("not a checkpoint at all, but long enough", "does not start like");
  refused(good.substr(0, good.size() - 1), "cut short");
  refused(good + "x", "header says");
  for (std::size_t at : {std::size_t(40), good.size() / 2, good.size() - 1}) {
    std::string flipped = good;
    flipped[at] ^= 0x10;
    refused(flipped, "checksum");
  }
  std::string version = good;
  version[8] = 99;
  refused(version, "format version 99");
}

TEST(CheckpointStore, KeepsTheNewestAndFallsBackPastADamagedOne) {
  TempDir dir;
  CheckpointStore store(dir / "checkpoints", 2);
  SimulationState s = sample_state();
  for (std::uint64_t step : {10, 20, 30}) {
    s.step = step;
    store.save({.run_id = "run", .fingerprint = "fp", .input = "in"}, s, {});
  }
  const auto files = store.files();
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "step_000000000020.ckpt");
  EXPECT_EQ(files[1].filename(), "step_000000000030.ckpt");
  fs::path from;
  EXPECT_EQ(store.load_latest(&from).state.step, 30u);
  // Cut the newest short, as a machine crash before the data reached the disk could.
  fs::resize_file(files[1], 100);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(store.load_latest(&from).state.step, 20u);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("trying an older one"), std::string::npos);
  EXPECT_EQ(from, files[0]);
  fs::resize_file(files[0], 0);
  ::testing::internal::CaptureStderr();
  EXPECT_THROW(store.load_latest(), InputError);
  ::testing::internal::GetCapturedStderr();
  // What a write cut by a kill leaves behind goes too.
  std::ofstream(dir / "checkpoints" / ".step_000000000040.ckpt.tmp.1.0") << "cut";
  store.remove_all();
  EXPECT_FALSE(fs::exists(dir / "checkpoints"));
  EXPECT_THROW(store.load_latest(), InputError);
}

TEST(CheckpointStore, AFailedWriteLeavesTheLastGoodCheckpoint) {
  TempDir dir;
  CheckpointStore store(dir / "checkpoints", 1);
  SimulationState s = sample_state();
  s.step = 1;
  const fs::path good = store.save({.run_id = "run", .fingerprint = "fp", .input = "in"}, s, {});
  const std::string before = read_file(good);
  // A folder where the new file should go makes its rename fail, as a full
  // disk makes its write fail (tests/cli/checkpoint_resume.sh does that).
  s.step = 2;
  fs::create_directories(dir / "checkpoints" / CheckpointStore::file_name(2) / "x");
  EXPECT_THROW(store.save({.run_id = "run", .fingerprint = "fp", .input = "in"}, s, {}), RuntimeFailure);
  EXPECT_EQ(read_file(good), before);
  ASSERT_EQ(store.files().size(), 1u);
  EXPECT_EQ(store.load_latest().state.step, 1u);
}

TEST(CheckpointOutputs, CsvAndFramesContinueAfterTheCheckpointsRows) {
  TempDir dir;
  const std::vector<CsvColumn> cols = {{"time", "s"}, {"step", "-"}};
  {
    CsvWriter csv(dir / "log.csv", cols);
    for (int k = 0; k < 5; ++k) csv.row({0.1 * k, double(k)});
  }
  {
    // The checkpoint was taken after 3 rows; rows 4 and 5 came later and go.
    CsvWriter csv = CsvWriter::continue_after(dir / "log.csv", cols, 3);
    csv.row({9.0, 9.0});
  }
  EXPECT_EQ(read_file(dir / "log.csv"), "time [s],step [-]\n0,0\n0.1,1\n0.2,2\n9,9\n");
  EXPECT_THROW(CsvWriter::continue_after(dir / "log.csv", cols, 5), RuntimeFailure);          // rows missing
  EXPECT_THROW(CsvWriter::continue_after(dir / "log.csv", {{"t", "s"}}, 1), RuntimeFailure);  // other header

  ParticleSet ps(2);
  ps.add({0, 0, 0}, ParticleRole::Fluid, 0, 0);
  {
    FrameWriter frames(dir.path());
    for (int k = 0; k < 4; ++k) frames.write(ps, 0.5 * k);
  }
  FrameWriter resumed = FrameWriter::continue_after(dir.path(), 2);
  EXPECT_EQ(resumed.frame_count(), 2u);
  resumed.write(ps, 0.75);
  ASSERT_EQ(resumed.collection().entries().size(), 3u);
  EXPECT_EQ(resumed.collection().entries()[2].file, resumed.frame_file(2));
  EXPECT_THROW(FrameWriter::continue_after(dir.path(), 4), RuntimeFailure);
}

TEST(CheckpointIdentity, AChangedScenarioIsRefusedWithItsDifferences) {
  const Scenario a = dam_break("classic");
  Scenario b = dam_break("consistent");
  EXPECT_NO_THROW(refuse_changed_scenario(scenario_fingerprint(a), scenario_fingerprint(a), "ck"));
  Scenario threads =
      load_scenario_file(MPSOIL_SOURCE_DIR "/examples/dam_break_2d.toml",
                         {"simulation.end_time=0.1", "solver.scheme=classic", "simulation.threads=1"});
  EXPECT_NO_THROW(refuse_changed_scenario(scenario_fingerprint(a), scenario_fingerprint(threads), "ck"))
      << "the thread count does not change a result";
  try {
    refuse_changed_scenario(scenario_fingerprint(a), scenario_fingerprint(b), "ck");
    FAIL() << "a changed scheme was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.scheme: was \"classic\", now \"consistent\""),
              std::string::npos)
        << e.what();
  }
  const auto d = json_differences(nlohmann::json{{"t", "a\nb\nc"}}, nlohmann::json{{"t", "a\nB\nc"}});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0], "t: line 2 was \"b\", now \"B\"");
}

// The heart of restart: a simulation built from a checkpointed state runs
// on exactly as the one that wrote it.
class ResumedSimulation : public ::testing::TestWithParam<const char*> {};

TEST_P(ResumedSimulation, ContinuesBitForBit) {
  const Scenario sc = dam_break(GetParam());
  Simulation whole(sc, {});
  for (int k = 0; k < 12; ++k) whole.step();
  const Checkpoint c = decode_checkpoint(encode_checkpoint({}, whole.state(), {}), "memory");
  Simulation resumed(sc, SimulationOptions{.resume_from = &c.state});
  for (int k = 0; k < 12; ++k) {
    whole.step();
    resumed.step();
  }
  const ParticleSet &a = whole.state().particles, &b = resumed.state().particles;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(whole.state().time, resumed.state().time);
  EXPECT_EQ(whole.state().dt, resumed.state().dt);
  EXPECT_EQ(differing_particles(whole, resumed), 0u) << "of " << a.size() << " particles";
}

INSTANTIATE_TEST_SUITE_P(Schemes, ResumedSimulation, ::testing::Values("classic", "consistent"));

// The classic pressure solve carries its AMG hierarchy over steps, which a
// checkpoint does not hold. A checkpoint taken where the next solve sets up
// afresh (at_resumable_step) resumes bit for bit; one taken in between does
// not (the reason run() waits for such a step before it writes one).
TEST(ResumedSimulation, CarriedAmgHierarchyResumesFromAFreshSetUp) {
  const Scenario sc = load_scenario_file(
      MPSOIL_SOURCE_DIR "/examples/dam_break_2d.toml",
      {"simulation.end_time=0.1", "simulation.particle_spacing=3.65mm", "solver.scheme=classic",
       "pressure.preconditioner=amg", "pressure.preconditioner_reuse=3"});
  Simulation whole(sc, {});
  // A fresh set-up, up to three carried over, a fresh one again.
  std::vector<bool> resumable;
  for (int k = 0; k < 6; ++k) {
    whole.step();
    resumable.push_back(whole.at_resumable_step());
  }
  ASSERT_NE(std::count(resumable.begin(), resumable.end(), false), 0) << "no step carried the hierarchy over";
  ASSERT_NE(std::count(resumable.begin(), resumable.end(), true), 0) << "no fresh set-up within 6 steps";
  while (whole.at_resumable_step()) whole.step();
  // Between two fresh set-ups: a checkpoint here is not resumed bit for bit.
  const Checkpoint between = decode_checkpoint(encode_checkpoint({}, whole.state(), {}), "memory");
  Simulation resumed_between(sc, SimulationOptions{.resume_from = &between.state});
  while (!whole.at_resumable_step()) {
    whole.step();
    resumed_between.step();
  }
  const Checkpoint at = decode_checkpoint(encode_checkpoint({}, whole.state(), {}), "memory");
  Simulation resumed(sc, SimulationOptions{.resume_from = &at.state});
  for (int k = 0; k < 12; ++k) {
    whole.step();
    resumed.step();
    resumed_between.step();
  }
  EXPECT_EQ(whole.state().time, resumed.state().time);
  EXPECT_EQ(differing_particles(whole, resumed), 0u)
      << "of " << whole.state().particles.size() << " particles";
  EXPECT_GT(differing_particles(whole, resumed_between), 0u)
      << "a checkpoint between two fresh set-ups resumed bit for bit: then run() need not wait";
}
