#include "core/thread_placement.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <pthread.h>
#include <sched.h>

#include <cstdlib>
#include <vector>

namespace mpsoil {

namespace {
ThreadPlacement& last_placement() {
  static ThreadPlacement placement{false, "not placed"};
  return placement;
}

ThreadPlacement decide_and_pin() {
  for (const char* var : {"OMP_PROC_BIND", "OMP_PLACES", "GOMP_CPU_AFFINITY"})
    if (std::getenv(var)) return {false, fmt::format("left to the OpenMP runtime ({} is set)", var)};
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0)
    return {false, "not pinned: the allowed cores are unknown"};
  std::vector<int> cores;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &allowed)) cores.push_back(c);
  const int threads = omp_get_max_threads();
  if (threads < 2) return {false, "not pinned: one thread"};
  if (threads != static_cast<int>(cores.size()))
    return {false, fmt::format("not pinned: {} threads on {} cores", threads, cores.size())};
  int failures = 0;
#pragma omp parallel num_threads(threads) reduction(+ : failures)
  {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cores[static_cast<std::size_t>(omp_get_thread_num())], &one);
    if (pthread_setaffinity_np(pthread_self(), sizeof one, &one) != 0) ++failures;
  }
  if (failures > 0)
    return {false, fmt::format("not pinned: {} of {} threads could not be bound", failures, threads)};
  return {true, fmt::format("pinned, one thread to each of {} cores", threads)};
}

}  // namespace

ThreadPlacement place_threads() { return last_placement() = decide_and_pin(); }

const ThreadPlacement& thread_placement() { return last_placement(); }

}  // namespace mpsoil
