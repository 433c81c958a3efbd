#pragma once
// The per-particle passes of a step (moves, velocity updates, maxima) as
// parallel loops. Contiguous ranges, like the pair loops and the neighbour
// list build: thread t gets nearly the same particles in every pass, so the
// positions and velocities it writes stay in its own cache. Run serial,
// each of these passes kept the second core waiting.
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/work_split.hpp"

namespace mpsoil {

// Below this many items a loop runs on one thread: the fork costs more.
inline constexpr std::size_t kParallelMinItems = 4096;

// Each call site (each F) has its own WorkSplit (core/work_split.hpp): the
// ranges stay contiguous and move between calls only as far as it takes the
// threads to finish together.
template <class F>
void parallel_for(std::size_t n, F&& f) {
  static WorkSplit split;
  split_for(split, n, n > kParallelMinItems, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) f(i);
  });
}

// max over i of f(i) (and 0 for none); max is exact, so the result does
// not depend on the thread count or the split.
template <class F>
double parallel_max(std::size_t n, F&& f) {
  static WorkSplit split;
  std::vector<double> largest(static_cast<std::size_t>(omp_get_max_threads()), 0.0);
  split_for(split, n, n > kParallelMinItems, [&](std::size_t b, std::size_t e) {
    double m = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      const double v = f(i);
      if (v > m) m = v;
    }
    largest[static_cast<std::size_t>(omp_get_thread_num())] = m;
  });
  return *std::max_element(largest.begin(), largest.end());
}

}  // namespace mpsoil
