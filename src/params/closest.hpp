#pragma once
// "Did you mean ...?" for mistyped keys and choices.
#include <string>
#include <string_view>
#include <vector>

namespace mpsoil::params {

// Edit distance (insertions, deletions, substitutions, adjacent swaps).
int edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word`, or "" when nothing is reasonably close.
std::string closest(std::string_view word, const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" or "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace mpsoil::params
