#pragma once
// "Did you mean ...?" for misspelled names in pipeline files.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace utx::graph {

// Levenshtein distance (insert, delete, substitute: cost 1 each).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `name`, if close enough to be a plausible typo; else empty.
std::string closest_match(std::string_view name, const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" or empty.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

// A suggestion costs |name| x |candidate| steps per candidate. Checking a file with many wrong
// names against many candidates (its own node names) would be quadratic, so the checks of one
// file share a budget of steps and stop suggesting once it is spent.
class SuggestionBudget {
 public:
  explicit SuggestionBudget(std::size_t steps = std::size_t{1} << 25) : steps_left_(steps) {}
  // " (did you mean 'x'?)", or empty when nothing is close or the budget cannot pay for the search.
  std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

 private:
  std::size_t steps_left_;
};

}  // namespace utx::graph
