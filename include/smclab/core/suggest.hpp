#pragma once

#include <string>
#include <vector>

namespace smclab::core {

/// " (did you mean 'x'?)" for the candidate closest to `typed` — by edit distance (insertions,
/// deletions, substitutions and swaps of neighbours), ignoring case — when it is close enough
/// to be a typo (at most 1 edit for names up to 4 characters, 2 up to 8, 3 beyond), else "".
std::string DidYouMean(const std::string& typed, const std::vector<std::string>& candidates);
/// The candidate DidYouMean names, or "".
std::string Closest(const std::string& typed, const std::vector<std::string>& candidates);

/// The one candidate equal to `typed` ignoring case, or "" (none, or several).
std::string CaseInsensitiveMatch(const std::string& typed,
                                 const std::vector<std::string>& candidates);

}  // namespace smclab::core
