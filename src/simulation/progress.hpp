#pragma once
// Progress for a person: simulated time, step, dt, solver iterations,
// elapsed time and ETA. On a terminal an updating bar (redrawn at most a few
// times a second); otherwise a plain line every few seconds, so logs of
// batch runs stay readable.
#include <chrono>
#include <cstdio>
#include <string>

#include "solver/step_report.hpp"

namespace mpsoil {

class Progress {
 public:
  Progress(double end_time, bool quiet, std::FILE* out = stderr);
  void update(double time, std::uint64_t step, const StepReport& report);
  void finish(double time, std::uint64_t step, const std::string& status);
  // A message line of its own (the bar, on a terminal, is redrawn below it
  // at the next update); nothing when quiet.
  void note(const std::string& text);

 private:
  std::string line(double time, std::uint64_t step, const StepReport& r, double elapsed) const;

  double end_time_;
  bool quiet_;
  bool tty_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace mpsoil
