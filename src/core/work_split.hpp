#pragma once
// Contiguous per-thread ranges of a parallel loop, sized by how fast each
// thread got through its range the last times the loop ran.
//
// Equal static ranges make every loop wait for its slowest thread. Two
// things make threads unequal: the cores (on a shared VM one vCPU can run
// half as fast as the other for minutes, the 2-core machine of
// docs/PERFORMANCE.md did; hybrid CPUs have fast and slow cores), and the
// rows (a pass over the fluid rows has nothing to do on the wall rows, which
// sit together in cell order). A WorkSplit keeps one share per thread and
// moves it towards the rate (items per second) each thread reached, so the
// threads finish together, while the ranges stay contiguous and in thread
// order: thread t keeps nearly the same items from one call to the next, and
// with them its cache. Dynamic scheduling balances as well but hands the
// items out anew every time (a 2-D dam-break step took 30 % longer with it).
//
// The split changes which thread does an item, never what is computed for
// it: the loops that use it write per item, and their reductions go by
// fixed chunks (linear/kernels.hpp), so results stay bitwise those of any
// other split and thread count.
//
// Not thread-safe: begin() may be called concurrently from the threads of
// one region, learn() only outside it.
#include <omp.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <span>

namespace mpsoil {

class WorkSplit {
 public:
  static constexpr int kMaxThreads = 64;

  // First item of thread t of a team of nt over [0, n): begin(n, 0, nt) = 0,
  // begin(n, nt, nt) = n, non-decreasing in t. Equal ranges until the split
  // has learnt for this team size.
  std::size_t begin(std::size_t n, int t, int nt) const {
    if (t <= 0) return 0;
    if (t >= nt) return n;
    if (nt != team_) return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
    const auto b = static_cast<std::size_t>(start_[static_cast<std::size_t>(t)] * static_cast<double>(n));
    return b < n ? b : n;
  }

  // After a run of the loop over n items by a team of nt: thread t spent
  // seconds[t] on its range begin(n, t, nt) .. begin(n, t + 1, nt), under
  // the shares it has now.
  void learn(std::size_t n, int nt, std::span<const double> seconds);
  // The same summed over several loops run under the same shares (a solve's
  // kernels): thread t did items[t] in seconds[t].
  void learn_rates(int nt, std::span<const double> items, std::span<const double> seconds);

  // Thread t's share of the items (1 / nt until learnt).
  double share(int t, int nt) const;

 private:
  int team_ = 0;
  // start_[t]: fraction of the items before thread t (start_[team_] = 1).
  std::array<double, kMaxThreads + 1> start_{};
};

// What the threads of a region spent on their ranges, for a WorkSplit to
// learn from after the region: each thread adds to its own slot. A team
// larger than a WorkSplit handles is measured by nobody and taught nothing
// (its loops are split evenly).
class ThreadTimes {
 public:
  using Clock = std::chrono::steady_clock;
  // Thread t worked on `items` items from t0 until now.
  void add(int t, Clock::time_point t0, double items = 0.0) {
    if (t < 0 || t >= WorkSplit::kMaxThreads) return;
    Slot& slot = slots_[static_cast<std::size_t>(t)];
    slot.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    slot.items += items;
  }
  // After a loop over n items by a team of nt (WorkSplit::learn).
  void teach(WorkSplit& split, std::size_t n, int nt) const {
    if (nt > WorkSplit::kMaxThreads) return;
    const auto seconds = gather(&Slot::seconds, nt);
    split.learn(n, nt, first(seconds, nt));
  }
  // After several loops under the same shares, from the items added
  // (WorkSplit::learn_rates).
  void teach_rates(WorkSplit& split, int nt) const {
    if (nt > WorkSplit::kMaxThreads) return;
    const auto items = gather(&Slot::items, nt), seconds = gather(&Slot::seconds, nt);
    split.learn_rates(nt, first(items, nt), first(seconds, nt));
  }

 private:
  // A cache line per thread: the threads of a solve add to their slots at
  // the end of every loop, and adjacent slots bounced one line between the
  // cores at each of them.
  struct alignas(64) Slot {
    double seconds = 0.0, items = 0.0;
  };
  std::array<double, WorkSplit::kMaxThreads> gather(double Slot::*field, int nt) const {
    std::array<double, WorkSplit::kMaxThreads> out{};
    for (int t = 0; t < nt && t < WorkSplit::kMaxThreads; ++t)
      out[static_cast<std::size_t>(t)] = slots_[static_cast<std::size_t>(t)].*field;
    return out;
  }
  static std::span<const double> first(const std::array<double, WorkSplit::kMaxThreads>& a, int nt) {
    return {a.data(), static_cast<std::size_t>(nt < 0 ? 0 : nt)};
  }
  std::array<Slot, WorkSplit::kMaxThreads> slots_{};
};

// body(b, e) on every thread of a region, over its WorkSplit range, timed,
// and the split learns from the times. One thread (no region) where
// `parallel` is false. body must not throw.
template <class Body>
void split_for(WorkSplit& split, std::size_t n, bool parallel, Body&& body) {
  if (!parallel || omp_get_max_threads() < 2) {
    body(std::size_t{0}, n);
    return;
  }
  ThreadTimes times;
  int team = 1;
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    if (t == 0) team = nt;
    const auto t0 = ThreadTimes::Clock::now();
    body(split.begin(n, t, nt), split.begin(n, t + 1, nt));
    times.add(t, t0);
  }
  times.teach(split, n, team);
}

}  // namespace mpsoil
