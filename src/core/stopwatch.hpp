#pragma once
// Wall-clock seconds for the phase timings of a step (log.csv's t_*
// columns) and the checkpoint clock.
#include <chrono>

namespace mpsoil {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace mpsoil
