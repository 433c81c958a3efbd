#pragma once
// The per-particle passes of a step (moves, velocity updates, maxima) as
// parallel loops. Static contiguous chunks, like the pair loops and the
// neighbour list build: thread t gets the same particles in every pass, so
// the positions and velocities it writes stay in its own cache. Run serial,
// each of these passes kept the second core waiting.
#include <cstddef>
#include <cstdint>

namespace mpsoil {

// Below this many items a loop runs on one thread: the fork costs more.
inline constexpr std::size_t kParallelMinItems = 4096;

template <class F>
void parallel_for(std::size_t n, F&& f) {
  const auto m = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) if (n > kParallelMinItems)
  for (std::int64_t i = 0; i < m; ++i) f(static_cast<std::size_t>(i));
}

// max over i of f(i) (and 0 for none); max is exact, so the result does
// not depend on the thread count.
template <class F>
double parallel_max(std::size_t n, F&& f) {
  const auto m = static_cast<std::int64_t>(n);
  double largest = 0.0;
#pragma omp parallel for schedule(static) reduction(max : largest) if (n > kParallelMinItems)
  for (std::int64_t i = 0; i < m; ++i) {
    const double v = f(static_cast<std::size_t>(i));
    if (v > largest) largest = v;
  }
  return largest;
}

}  // namespace mpsoil
