#include "params/closest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace mpsoil::params {

int edit_distance(std::string_view a, std::string_view b) {
  // Optimal string alignment distance; small strings, so O(|a||b|) is fine.
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (same ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::string closest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : candidates) {
    int dist = edit_distance(word, c);
    // A candidate that contains the word (or the reverse) is a strong hint:
    // "spacing" for "particle_spacing".
    if (c.find(word) != std::string::npos || word.find(c) != std::string_view::npos) dist = std::min(dist, 2);
    if (dist < best_d) {
      best_d = dist;
      best = c;
    }
  }
  // Only suggest what is plausibly a typo of the word.
  const int limit = std::max<int>(2, static_cast<int>(word.size()) / 2);
  return best_d <= limit ? best : std::string();
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string c = closest(word, candidates);
  return c.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", c);
}

}  // namespace mpsoil::params
