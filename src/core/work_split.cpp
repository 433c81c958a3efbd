#include "core/work_split.hpp"

#include <algorithm>

namespace mpsoil {

namespace {
// How far one measurement moves the shares: a loop's time jitters by a few
// per cent from call to call (interrupts, the other vCPU's load), and the
// imbalance it corrects changes over many steps, not within one.
constexpr double kLearnRate = 0.3;
// Below this much work per call the times are mostly noise (a loop of a few
// microseconds in the 2-D dam break varied threefold from call to call, and
// its shares wandered between 0.38 and 0.56), and the balance matters little.
constexpr double kMinSeconds = 20e-6;
// No thread's share falls (much: the shares are normalised after the
// floor) below this fraction of an even one: a thread that happened to stall
// once must get items again to be measured.
constexpr double kMinShare = 0.2;
}  // namespace

double WorkSplit::share(int t, int nt) const {
  if (t < 0 || t >= nt) return 0.0;
  if (nt != team_) return 1.0 / nt;
  return start_[static_cast<std::size_t>(t) + 1] - start_[static_cast<std::size_t>(t)];
}

void WorkSplit::learn(std::size_t n, int nt, std::span<const double> seconds) {
  if (nt < 2 || nt > kMaxThreads || seconds.size() < static_cast<std::size_t>(nt)) return;
  std::array<double, kMaxThreads> items{};
  for (int t = 0; t < nt; ++t)
    items[static_cast<std::size_t>(t)] = static_cast<double>(begin(n, t + 1, nt) - begin(n, t, nt));
  learn_rates(nt, std::span<const double>(items.data(), static_cast<std::size_t>(nt)), seconds);
}

void WorkSplit::learn_rates(int nt, std::span<const double> items, std::span<const double> seconds) {
  if (nt < 2 || nt > kMaxThreads || items.size() < static_cast<std::size_t>(nt) ||
      seconds.size() < static_cast<std::size_t>(nt))
    return;
  const auto u = static_cast<std::size_t>(nt);
  std::array<double, kMaxThreads> rate{};
  double rate_sum = 0.0, longest = 0.0;
  for (std::size_t t = 0; t < u; ++t) {
    // A thread without items or time tells nothing; the shares stay.
    if (!(items[t] > 0.0) || !(seconds[t] > 0.0)) return;
    rate[t] = items[t] / seconds[t];
    rate_sum += rate[t];
    longest = std::max(longest, seconds[t]);
  }
  if (longest < kMinSeconds) return;
  std::array<double, kMaxThreads> share{};
  for (std::size_t t = 0; t < u; ++t) {
    const double old = this->share(static_cast<int>(t), nt);
    share[t] = std::max(kMinShare / nt, (1.0 - kLearnRate) * old + kLearnRate * rate[t] / rate_sum);
  }
  double total = 0.0;
  for (std::size_t t = 0; t < u; ++t) total += share[t];
  team_ = nt;
  start_[0] = 0.0;
  for (std::size_t t = 0; t < u; ++t) start_[t + 1] = start_[t] + share[t] / total;
  start_[u] = 1.0;
}

}  // namespace mpsoil
