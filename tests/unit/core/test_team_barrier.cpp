// TeamBarrier (core/team_barrier.hpp), the spinning barrier of the solve's
// region: no thread leaves a barrier before every thread has reached it,
// what a thread wrote before it is seen by all after it, first_to_arrive()
// picks exactly one thread per call, and OMP_WAIT_POLICY=passive turns
// spinning off. Teams larger than the machine's cores exercise the yield.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "core/team_barrier.hpp"

using mpsoil::TeamBarrier;

TEST(TeamBarrier, EveryThreadSeesEveryWriteOfTheRoundBefore) {
  for (const int team : {2, 3, 5}) {
    SCOPED_TRACE(std::to_string(team) + " threads");
    constexpr int kRounds = 2000;
    TeamBarrier barrier(team);
    std::vector<int> slot(static_cast<std::size_t>(team), -1);
    std::atomic<int> stale{0}, early{0}, got_team{0};
    std::atomic<int> arrived{0};
#pragma omp parallel num_threads(team)
    {
      const int t = omp_get_thread_num();
      if (t == 0) got_team = omp_get_num_threads();
#pragma omp barrier
      if (got_team == team) {
        for (int round = 0; round < kRounds; ++round) {
          // Plain writes, published by the barrier alone.
          slot[static_cast<std::size_t>(t)] = round;
          arrived.fetch_add(1, std::memory_order_relaxed);
          barrier.arrive_and_wait();
          if (arrived.load(std::memory_order_relaxed) < (round + 1) * team) ++early;
          for (int u = 0; u < team; ++u)
            if (slot[static_cast<std::size_t>(u)] != round) ++stale;
          // Nobody writes the next round's slots before all have read.
          barrier.arrive_and_wait();
        }
      }
    }
    ASSERT_EQ(got_team.load(), team) << "the runtime gave a smaller team";
    EXPECT_EQ(early.load(), 0) << "a thread left a barrier before all had arrived";
    EXPECT_EQ(stale.load(), 0) << "a write before the barrier was not seen after it";
  }
}

TEST(TeamBarrier, FirstToArriveIsOneThreadPerCall) {
  for (const int team : {2, 3}) {
    SCOPED_TRACE(std::to_string(team) + " threads");
    constexpr int kCalls = 2000;
    TeamBarrier barrier(team);
    std::vector<int> winners(kCalls, 0);
    std::atomic<int> got_team{0};
#pragma omp parallel num_threads(team)
    {
      if (omp_get_thread_num() == 0) got_team = omp_get_num_threads();
#pragma omp barrier
      if (got_team == team) {
        for (int c = 0; c < kCalls; ++c) {
          // The work of an OpenMP `single`: one thread writes, all read.
          if (barrier.first_to_arrive()) winners[static_cast<std::size_t>(c)] += 1;
          barrier.arrive_and_wait();
        }
      }
    }
    ASSERT_EQ(got_team.load(), team);
    int wrong = 0;
    for (const int w : winners) wrong += w != 1;
    EXPECT_EQ(wrong, 0) << "calls with no or several first threads";
  }
}

TEST(TeamBarrier, PassiveWaitPolicyTurnsSpinningOff) {
  const char* before = std::getenv("OMP_WAIT_POLICY");
  const std::optional<std::string> saved = before ? std::optional<std::string>(before) : std::nullopt;
  for (const auto& [value, spins] :
       {std::pair{"passive", false}, std::pair{"PASSIVE", false}, std::pair{"Passive", false},
        std::pair{"active", true}, std::pair{"passively", true}, std::pair{"", true}}) {
    ::setenv("OMP_WAIT_POLICY", value, 1);
    EXPECT_EQ(TeamBarrier::spinning_allowed(), spins) << "OMP_WAIT_POLICY=" << value;
  }
  ::unsetenv("OMP_WAIT_POLICY");
  EXPECT_TRUE(TeamBarrier::spinning_allowed());
  if (saved) ::setenv("OMP_WAIT_POLICY", saved->c_str(), 1);
}
