#pragma once
// Vector kernels of the Krylov solvers, OpenMP-parallel and deterministic.
//
// A floating-point sum depends on its order. OpenMP's `reduction(+:s)`
// leaves the order to the runtime, so two runs of the same solve could
// differ in the last bit, and after a few hundred CG iterations in the
// iteration count. Here every reduction splits [0, n) into a number of
// chunks that depends only on n (never on the thread count), sums each chunk
// left to right, and adds the chunk sums in chunk order. The result is
// bitwise identical for any thread count, and the chunk buffer lives on the
// stack, so nothing is allocated per call.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/team_barrier.hpp"
#include "core/work_split.hpp"

namespace mpsoil::linear {

inline constexpr std::size_t kMaxReductionChunks = 512;
inline constexpr std::size_t kMinReductionChunk = 256;

// Chunk count used for a reduction over n items (depends only on n).
inline std::size_t reduction_chunks(std::size_t n) {
  return std::clamp<std::size_t>((n + kMinReductionChunk - 1) / kMinReductionChunk, 1, kMaxReductionChunks);
}

// Below this many rows a vector kernel runs on one thread: the fork/join of
// an OpenMP region costs more than the loop (the small pressure systems of
// a 2-D case solve several times faster this way). The chunking of the
// reductions does not depend on it, so results are the same either way.
inline constexpr std::int64_t kParallelMinRows = 8192;
// A matrix pass with few rows can still be long: the AMG restriction P^T
// has a coarse level's rows (~2000 in the 2-D dam break) but the
// prolongator's nonzeros, and ran on one thread while the other waited.
inline constexpr std::int64_t kParallelMinNonzeros = 16384;

// Two forms of every loop. A CG iteration with the AMG V-cycle is some 16
// short loops; each opening its own parallel region paid the fork/join
// every time (150 regions a step of the 2-D dam break, about 5 % of the
// step by the profile). So PcgSolver::solve opens one region per
// solve and runs the kernels in it, where a loop costs only the barrier at
// its end. Kernels are templates on `Team`:
//   Team = false  the loop opens its own region (`parallel for`), as any
//                 caller outside a region expects;
//   Team = true   the caller is every thread of an enclosing region, each
//                 with the same arguments; the loop is shared among them
//                 (an orphaned `omp for`) and ends at its implicit barrier,
//                 so what one loop writes is complete for the next.
// Both split the iterations the same way (static), and the reductions use
// the same chunks, so a solve gives bitwise the same result either way.

// The ranges of a team's loops: a region that sets one on each of its
// threads (PcgSolver::solve) has every team loop split by `split` instead of
// evenly, and each thread adds the time and the items of its ranges to
// `times`, from which the split learns after the region
// (core/work_split.hpp). The split moves items between threads, never
// changes what is computed for one, and the reductions go by fixed chunks,
// so the results stay the same.
struct TeamSplit {
  const WorkSplit* split = nullptr;
  ThreadTimes* times = nullptr;
  // The barrier at the end of each loop (core/team_barrier.hpp): shared by
  // the whole team, or null for OpenMP's.
  TeamBarrier* barrier = nullptr;
};
// The calling thread's TeamSplit, or null (even static ranges).
inline thread_local TeamSplit* team_split_of_thread = nullptr;

// for i in [0, n): f(i). `parallel` is the if-clause of the own region
// (Team = false); a team always shares the loop.
template <bool Team, class F>
inline void team_for(std::int64_t n, bool parallel, F&& f) {
  if constexpr (Team) {
    (void)parallel;
    if (TeamSplit* ts = team_split_of_thread) {
      const int nt = omp_get_num_threads(), t = omp_get_thread_num();
      const auto un = static_cast<std::size_t>(n);
      const auto b = static_cast<std::int64_t>(ts->split->begin(un, t, nt));
      const auto e = static_cast<std::int64_t>(ts->split->begin(un, t + 1, nt));
      const auto t0 = ThreadTimes::Clock::now();
      for (std::int64_t i = b; i < e; ++i) f(i);
      ts->times->add(t, t0, static_cast<double>(e - b));
      if (ts->barrier != nullptr) {
        ts->barrier->arrive_and_wait();
      } else {
#pragma omp barrier
      }
    } else {
#pragma omp for schedule(static)
      for (std::int64_t i = 0; i < n; ++i) f(i);
    }
  } else {
#pragma omp parallel for schedule(static) if (parallel)
    for (std::int64_t i = 0; i < n; ++i) f(i);
  }
}

// f() by one thread of a team (Team = true: the first to get there), the
// others waiting until it is done; what it wrote is then visible to all.
template <class F>
inline void team_single(F&& f) {
  TeamSplit* ts = team_split_of_thread;
  if (ts != nullptr && ts->barrier != nullptr) {
    if (ts->barrier->first_to_arrive()) f();
    ts->barrier->arrive_and_wait();
  } else {
#pragma omp single
    f();
  }
}

// part[c] = f(b, e) for the deterministic chunks [b, e) of [0, n), then
// their sum in chunk order; f must return the sum of its own range computed
// left to right, and may also write to arrays at indices in [b, e) (fused
// update + reduction).
template <bool Team, class F>
double sum_of_chunks(std::size_t n, double* part, F&& f) {
  const std::size_t nc = reduction_chunks(n);
  team_for<Team>(static_cast<std::int64_t>(nc), static_cast<std::int64_t>(n) > kParallelMinRows,
                 [&](std::int64_t c) {
                   const auto u = static_cast<std::size_t>(c);
                   part[u] = f(n * u / nc, n * (u + 1) / nc);
                 });
  double s = 0.0;
  for (std::size_t c = 0; c < nc; ++c) s += part[c];
  return s;
}

// Sums f(begin, end) over the deterministic chunks of [0, n) (see
// sum_of_chunks).
template <class F>
double chunked_sum(std::size_t n, F&& f) {
  std::array<double, kMaxReductionChunks> part;
  return sum_of_chunks<false>(n, part.data(), f);
}

// chunked_sum for a team: the chunk sums go to `part` (shared, at least
// kMaxReductionChunks entries), and every thread adds them in chunk order,
// so all get the same value, the one chunked_sum returns. A thread may still
// be adding while a faster one enters the next loop, so two reductions in a
// row must use different buffers; the barrier of the loop in between makes a
// buffer free again (callers alternate two).
template <class F>
double team_chunked_sum(std::size_t n, double* part, F&& f) {
  return sum_of_chunks<true>(n, part, f);
}

// The sum of x_i y_i over [b, e), left to right: the chunk of dot(), and
// of the dot products of a solve in one region (pcg.cpp).
struct DotChunk {
  const double* __restrict x;
  const double* __restrict y;
  double operator()(std::size_t b, std::size_t e) const {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s += x[i] * y[i];
    return s;
  }
};

// x . y (deterministic).
double dot(std::span<const double> x, std::span<const double> y);
// y = a x + y
void axpy(double a, std::span<const double> x, std::span<double> y);

// y = x (same sizes; the caller checks)
template <bool Team = false>
void copy(std::span<const double> x, std::span<double> y) {
  const auto n = static_cast<std::int64_t>(y.size());
  const double* __restrict from = x.data();
  double* __restrict to = y.data();
  team_for<Team>(n, n > kParallelMinRows, [&](std::int64_t i) { to[i] = from[i]; });
}

// x = value
template <bool Team = false>
void fill(std::span<double> x, double value) {
  const auto n = static_cast<std::int64_t>(x.size());
  double* __restrict to = x.data();
  team_for<Team>(n, n > kParallelMinRows, [&](std::int64_t i) { to[i] = value; });
}

}  // namespace mpsoil::linear
