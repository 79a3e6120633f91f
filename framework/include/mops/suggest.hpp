// "Did you mean …?" for keys, presets and plugin names.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace mops {

/// Edit distance (insertions, deletions, substitutions, adjacent transpositions).
std::size_t EditDistance(std::string_view a, std::string_view b);

/// The candidate closest to `word` when it is close enough to be a plausible typo, else "".
std::string ClosestMatch(std::string_view word, const std::vector<std::string>& candidates);

/// " Did you mean 'x'?" or "" when nothing is close.
std::string DidYouMean(std::string_view word, const std::vector<std::string>& candidates);

/// "a, b, c" (or "(none)").
std::string JoinNames(const std::vector<std::string>& names);

}  // namespace mops
