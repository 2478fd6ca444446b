#pragma once
// The one rule for which photos are held out for evaluation (`utexgen eval --holdout K` and
// `utexgen run --holdout K` must agree): the views sorted by name, index i held out when
// i % K == K - 1. K < 2 holds nothing out.

#include <algorithm>
#include <string>
#include <vector>

namespace utx::eval {

inline std::vector<std::string> held_out_views(std::vector<std::string> view_names, int k) {
  std::vector<std::string> held;
  if (k < 2) return held;
  std::sort(view_names.begin(), view_names.end());
  for (std::size_t i = 0; i < view_names.size(); ++i)
    if (i % static_cast<std::size_t>(k) == static_cast<std::size_t>(k - 1)) held.push_back(view_names[i]);
  return held;
}

inline bool is_held_out(const std::string& name, const std::vector<std::string>& view_names, int k) {
  const std::vector<std::string> held = held_out_views(view_names, k);
  return std::find(held.begin(), held.end(), name) != held.end();
}

}  // namespace utx::eval
