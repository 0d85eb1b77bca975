// "Did you mean" suggestions for names (models, scene keys, parameters).
#include <wetbed/kernel/errors.hpp>

#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

namespace wetbed {
namespace {

std::string lower(const std::string &s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Optimal-string-alignment (restricted Damerau–Levenshtein) distance: insertions,
// deletions, substitutions and transpositions of adjacent characters each cost 1.
// A swapped pair of letters ("rabinovihc") is one typo, not two.
std::size_t osa_distance(const std::string &a, const std::string &b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> prev2(m + 1), prev(m + 1), cur(m + 1);
  for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        cur[j] = std::min(cur[j], prev2[j - 2] + 1);
    }
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return prev[m];
}

}  // namespace

// The closest candidate (case-insensitive), or "" unless its distance is at most
// max(2, len/3) where len is the length of `word`: short names tolerate two typos, long
// ones a third of their length. Ties go to the earlier candidate.
std::string did_you_mean(const std::string &word, const std::vector<std::string> &candidates) {
  const std::string w = lower(word);
  const std::size_t limit = std::max<std::size_t>(2, w.size() / 3);
  std::size_t best = limit + 1;
  std::string best_name;
  for (const auto &c : candidates) {
    const std::size_t d = osa_distance(w, lower(c));
    if (d < best) {
      best = d;
      best_name = c;
    }
  }
  return best <= limit ? best_name : std::string();
}

}  // namespace wetbed
