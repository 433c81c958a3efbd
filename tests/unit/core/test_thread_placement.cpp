// place_threads (core/thread_placement): pins one thread to each core only
// when the run has every core it may use, and leaves placement alone when
// the OpenMP environment asks for one or when there are fewer threads.
#include <gtest/gtest.h>
#include <omp.h>
#include <pthread.h>
#include <sched.h>

#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "core/thread_placement.hpp"

using namespace mpsoil;

namespace {

// Restores the affinity of every pool thread and the thread count, so that
// later tests in the same process run as before.
class PlacementRestore {
 public:
  PlacementRestore() : threads_(omp_get_max_threads()) {
    CPU_ZERO(&allowed_);
    sched_getaffinity(0, sizeof allowed_, &allowed_);
  }
  ~PlacementRestore() {
    const int pool = std::max(threads_, cores());
#pragma omp parallel num_threads(pool)
    pthread_setaffinity_np(pthread_self(), sizeof allowed_, &allowed_);
    omp_set_num_threads(threads_);
  }
  int cores() const { return CPU_COUNT(&allowed_); }

 private:
  int threads_;
  cpu_set_t allowed_;
};

bool placement_env_set() {
  for (const char* var : {"OMP_PROC_BIND", "OMP_PLACES", "GOMP_CPU_AFFINITY"})
    if (std::getenv(var)) return true;
  return false;
}

}  // namespace

TEST(ThreadPlacement, PinsOneThreadToEachCoreWhenTheRunHasThemAll) {
  PlacementRestore restore;
  if (placement_env_set()) GTEST_SKIP() << "the OpenMP placement variables are set in this environment";
  if (restore.cores() < 2) GTEST_SKIP() << "one core: nothing to pin";
  omp_set_num_threads(restore.cores());
  const ThreadPlacement p = place_threads();
  ASSERT_TRUE(p.pinned) << p.reason;
  EXPECT_NE(p.reason.find("pinned"), std::string::npos) << p.reason;
  EXPECT_EQ(thread_placement().reason, p.reason);
  // Every thread of the next region runs on one core, each on its own.
  std::vector<int> core_of(static_cast<std::size_t>(restore.cores()), -1);
#pragma omp parallel num_threads(restore.cores())
  {
    cpu_set_t mine;
    CPU_ZERO(&mine);
    pthread_getaffinity_np(pthread_self(), sizeof mine, &mine);
    if (CPU_COUNT(&mine) == 1)
      for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &mine)) core_of[static_cast<std::size_t>(omp_get_thread_num())] = c;
  }
  const std::set<int> distinct(core_of.begin(), core_of.end());
  EXPECT_EQ(distinct.size(), core_of.size());
  EXPECT_EQ(distinct.count(-1), 0u) << "a thread was left on several cores";
}

TEST(ThreadPlacement, LeavesFewerOrMoreThreadsThanCoresAlone) {
  PlacementRestore restore;
  if (placement_env_set()) GTEST_SKIP() << "the OpenMP placement variables are set in this environment";
  omp_set_num_threads(1);
  ThreadPlacement p = place_threads();
  EXPECT_FALSE(p.pinned);
  EXPECT_EQ(p.reason, "not pinned: one thread");
  omp_set_num_threads(restore.cores() + 1);
  p = place_threads();
  EXPECT_FALSE(p.pinned);
  EXPECT_EQ(p.reason, "not pinned: " + std::to_string(restore.cores() + 1) + " threads on " +
                          std::to_string(restore.cores()) + " cores");
}

TEST(ThreadPlacement, LeavesPlacementToTheRuntimeWhenAsked) {
  PlacementRestore restore;
  const char* before = std::getenv("OMP_PROC_BIND");
  const std::string saved = before ? before : "";
  setenv("OMP_PROC_BIND", "false", 1);
  omp_set_num_threads(restore.cores());
  const ThreadPlacement p = place_threads();
  if (before)
    setenv("OMP_PROC_BIND", saved.c_str(), 1);
  else
    unsetenv("OMP_PROC_BIND");
  EXPECT_FALSE(p.pinned);
  EXPECT_EQ(p.reason, "left to the OpenMP runtime (OMP_PROC_BIND is set)");
}
