#include "graph/json_location.h"

#include <algorithm>

namespace utx::graph {

TextPosition position_of_byte(std::string_view text, std::size_t offset) {
  // The error is at the last byte read; offset 0 (nothing read, e.g. empty input) is the start.
  const std::size_t index = std::min(offset == 0 ? 0 : offset - 1, text.size());
  TextPosition pos;
  for (std::size_t i = 0; i < index; ++i) {
    if (text[i] == '\n') {
      ++pos.line;
      pos.column = 1;
    } else {
      ++pos.column;
    }
  }
  return pos;
}

std::string format_position(const TextPosition& position) {
  return "line " + std::to_string(position.line) + ", column " + std::to_string(position.column);
}

std::string pointer_append(const std::string& pointer, std::string_view token) {
  std::string result = pointer + "/";
  for (char c : token) {
    if (c == '~') result += "~0";
    else if (c == '/') result += "~1";
    else result += c;
  }
  return result;
}

}  // namespace utx::graph
