#pragma once
// "Did you mean ...?" for misspelled names in pipeline files.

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

}  // namespace utx::graph
