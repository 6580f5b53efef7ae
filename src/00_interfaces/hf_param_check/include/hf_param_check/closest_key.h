// The closest known key to a misspelled parameter name, for the C++ nodes' "unknown parameter ... (did you
// mean ...?)" errors (the C++ counterpart of hf_common.params' suggestion). Header-only, ROS-free.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace hf_param_check {

// Levenshtein distance (insertions, deletions, substitutions).
inline std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// The known key nearest to `key`, or "" when none is within max(3, |key| / 3) edits (not a plausible typo).
template <class Keys>
std::string closestKey(const std::string& key, const Keys& known) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, key.size() / 3) + 1;
  for (const auto& k : known) {
    const std::size_t d = editDistance(key, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

}  // namespace hf_param_check
