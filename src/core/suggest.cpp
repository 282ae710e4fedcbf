#include "smclab/core/suggest.hpp"

#include <algorithm>
#include <cctype>

namespace smclab::core {

namespace {

std::string Lower(const std::string& s) {
  std::string out = s;
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

/// Optimal string alignment distance (Damerau-Levenshtein with adjacent swaps).
std::size_t Distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

}  // namespace

std::string DidYouMean(const std::string& typed, const std::vector<std::string>& candidates) {
  const std::string pick = Closest(typed, candidates);
  return pick.empty() ? "" : " (did you mean '" + pick + "'?)";
}

std::string Closest(const std::string& typed, const std::vector<std::string>& candidates) {
  if (typed.empty() || typed.size() > 200) return "";
  const std::string t = Lower(typed);
  const std::size_t allowed = t.size() <= 4 ? 1 : t.size() <= 8 ? 2 : 3;
  std::size_t best = allowed + 1;
  std::string pick;
  for (const std::string& c : candidates) {
    const std::size_t d = Distance(t, Lower(c));
    if (d < best) {
      best = d;
      pick = c;
    }
  }
  return pick == typed ? "" : pick;
}

std::string CaseInsensitiveMatch(const std::string& typed,
                                 const std::vector<std::string>& candidates) {
  std::string found;
  const std::string t = Lower(typed);
  for (const std::string& c : candidates) {
    if (Lower(c) != t) continue;
    if (!found.empty()) return "";
    found = c;
  }
  return found;
}

}  // namespace smclab::core
