#pragma once
// A barrier for the threads of one OpenMP region that spin on a shared
// counter instead of entering libgomp.
//
// The pressure solve runs in one region and passes some 180 barriers a step
// of the 2-D dam break (one after each of its short loops). On the 2-core VM
// of docs/PERFORMANCE.md a libgomp barrier of two threads costs several
// times what this one does when both arrive together (the round trip of a
// cache line that bounds both: bench/core_latency.cpp): the arrival is one
// atomic add and the release one store that the waiting thread sees. It spins with a pause
// and, past a few thousand turns, yields the core between looks, so a team
// with more threads than cores (a test runner sharing the machine) still
// gets through, only slower.
//
// Spinning is what OMP_WAIT_POLICY=ACTIVE asks of OpenMP; a run told
// PASSIVE (the test suite is, as ctest runs several tests at once) should
// not spin, so callers ask spinning_allowed() first and use OpenMP's
// barrier otherwise.
//
// Every thread of the team must call arrive_and_wait() the same number of
// times. The writes a thread made before its call are visible to every
// thread after theirs (the add is acquire-release, the release store pairs
// with the waiters' acquire loads).
#include <atomic>
#include <cstdlib>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "core/text.hpp"

namespace mpsoil {

class TeamBarrier {
 public:
  explicit TeamBarrier(int threads) : threads_(threads) {}
  TeamBarrier(const TeamBarrier&) = delete;
  TeamBarrier& operator=(const TeamBarrier&) = delete;

  int threads() const { return threads_; }

  // False when OMP_WAIT_POLICY says PASSIVE (in any case). Read at every
  // call, not once: it costs nothing next to a solve, and a test can set it.
  static bool spinning_allowed() {
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    return policy == nullptr || !iequals(policy, "passive");
  }

  // True for the first thread of the team to call it, false for the others:
  // `if (first_to_arrive()) work(); arrive_and_wait();` is OpenMP's
  // `single` (whoever gets there first does the work). Every thread must
  // call it as often as the others: the k-th call of all of them takes the
  // claims k * threads .. k * threads + threads - 1.
  bool first_to_arrive() {
    return claims_.fetch_add(1, std::memory_order_relaxed) % static_cast<unsigned>(threads_) == 0;
  }

  void arrive_and_wait() {
    // Read before arriving: the phase cannot move on until this thread has
    // arrived, so this is the phase it waits to see end.
    const unsigned phase = phase_.load(std::memory_order_relaxed);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == threads_ - 1) {
      // The last to arrive resets the count for the next barrier before it
      // releases the others, who can only arrive again after the release.
      arrived_.store(0, std::memory_order_relaxed);
      phase_.store(phase + 1, std::memory_order_release);
      return;
    }
    for (unsigned spins = 0; phase_.load(std::memory_order_acquire) == phase;) {
      if (spins < kSpinsBeforeYield) {
        ++spins;
        pause();
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  // About 100 us of pausing on current x86 cores: far longer than any wait
  // inside a solve on its own cores, short against a time slice.
  static constexpr unsigned kSpinsBeforeYield = 4096;

  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
  }

  // On separate cache lines: the arrivals write one, the waiters read the
  // other.
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<unsigned> phase_{0};
  alignas(64) std::atomic<unsigned> claims_{0};
  const int threads_;
};

}  // namespace mpsoil
