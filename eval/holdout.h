#pragma once
// The one rule for which photos are held out for evaluation (`utexgen eval --holdout K` and
// `utexgen run --holdout K` must agree): the views sorted by name, index i held out when
// i % K == fold, fold K - 1 unless given (`--holdout-fold`). Running folds 0..K-1 holds every
// photo out once (cross-validation). K < 2 holds nothing out.

#include <algorithm>
#include <string>
#include <vector>

namespace utx::eval {

inline std::vector<std::string> held_out_views(std::vector<std::string> view_names, int k, int fold = -1) {
  std::vector<std::string> held;
  if (k < 2) return held;
  const std::size_t chosen = static_cast<std::size_t>(fold >= 0 && fold < k ? fold : k - 1);
  std::sort(view_names.begin(), view_names.end());
  for (std::size_t i = 0; i < view_names.size(); ++i)
    if (i % static_cast<std::size_t>(k) == chosen) held.push_back(view_names[i]);
  return held;
}

inline bool is_held_out(const std::string& name, const std::vector<std::string>& view_names, int k, int fold = -1) {
  const std::vector<std::string> held = held_out_views(view_names, k, fold);
  return std::find(held.begin(), held.end(), name) != held.end();
}

}  // namespace utx::eval
