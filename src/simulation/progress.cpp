#include "simulation/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>

#include "core/stopwatch.hpp"

namespace mpsoil {

namespace {
std::string clock_text(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
  return fmt::format("{:02}:{:02}", t / 60, t % 60);
}
}  // namespace

Progress::Progress(double end_time, bool quiet, std::FILE* out)
    : end_time_(end_time), quiet_(quiet), tty_(isatty(fileno(out)) != 0), out_(out) {
  start_ = last_ = std::chrono::steady_clock::now();
}

std::string Progress::line(double time, std::uint64_t step, const StepReport& r, double elapsed) const {
  const double frac = std::clamp(time / end_time_, 0.0, 1.0);
  const double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : -1.0;
  return fmt::format("t = {:.4g} / {:.4g} s  step {}  dt {:.3g} s  iters p {} v {}  elapsed {}  ETA {}", time,
                     end_time_, step, r.dt, r.pressure.iterations, r.viscosity.iterations, clock_text(elapsed),
                     clock_text(eta));
}

void Progress::update(double time, std::uint64_t step, const StepReport& report) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.25 : 5.0)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (tty_) {
    const int width = 24;
    const int filled = static_cast<int>(width * std::clamp(time / end_time_, 0.0, 1.0));
    fmt::print(out_, "\r[{}{}] {:3.0f}%  {}\x1b[K", std::string(static_cast<std::size_t>(filled), '#'),
               std::string(static_cast<std::size_t>(width - filled), '.'), 100.0 * time / end_time_,
               line(time, step, report, elapsed));
  } else {
    fmt::print(out_, "{}\n", line(time, step, report, elapsed));
  }
  std::fflush(out_);
}

void Progress::finish(double time, std::uint64_t step, const std::string& status) {
  if (quiet_) return;
  const double elapsed = seconds_since(start_);
  if (tty_) fmt::print(out_, "\r\x1b[K");
  fmt::print(out_, "{}: t = {:.6g} s after {} steps, wall time {}\n", status, time, step, clock_text(elapsed));
  std::fflush(out_);
}

void Progress::note(const std::string& text) {
  if (quiet_) return;
  if (tty_) fmt::print(out_, "\r\x1b[K");
  fmt::print(out_, "{}\n", text);
  std::fflush(out_);
}

}  // namespace mpsoil
