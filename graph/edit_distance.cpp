#include "graph/edit_distance.h"

#include <algorithm>
#include <numeric>

namespace utx::graph {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string closest_match(std::string_view name, const std::vector<std::string>& candidates) {
  // Beyond a third of the word, a "suggestion" is usually a different word altogether.
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string match = closest_match(name, candidates);
  return match.empty() ? std::string{} : " (did you mean '" + match + "'?)";
}

std::string SuggestionBudget::did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  std::size_t steps = 0;
  for (const auto& c : candidates) {
    steps += (name.size() + 1) * (c.size() + 1);
    if (steps > steps_left_) {
      steps_left_ = 0;  // a search it cannot pay ends the suggestions, so counting stays bounded too
      return {};
    }
  }
  steps_left_ -= steps;
  return graph::did_you_mean(name, candidates);
}

}  // namespace utx::graph
