#include "scene/text_lines.h"

#include <charconv>
#include <cmath>

namespace utx::scene {

bool TextLines::next(std::string_view& line) {
  if (position_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', position_);
  const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(position_, stop - position_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  position_ = end == std::string_view::npos ? text_.size() : end + 1;
  ++line_;
  return true;
}

bool TextLines::next_nonblank(std::string_view& line) {
  while (next(line))
    if (line.find_first_not_of(" \t") != std::string_view::npos) return true;
  return false;
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

bool parse_finite(std::string_view word, double& value) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  return error == std::errc() && end == word.data() + word.size() && !word.empty() && std::isfinite(value);
}

bool parse_count(std::string_view word, std::size_t& value) {
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  return error == std::errc() && end == word.data() + word.size() && !word.empty();
}

std::string quote_line(std::string_view line) {
  constexpr std::size_t kShown = 80;
  if (line.size() <= kShown) return "'" + std::string(line) + "'";
  return "'" + std::string(line.substr(0, kShown)) + "...' (" + std::to_string(line.size()) + " characters)";
}

}  // namespace utx::scene
