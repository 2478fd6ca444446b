#include "graph/json_limits.h"

#include <string>

#include "graph/json_location.h"

namespace utx::graph {

namespace {

bool is_json_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string at_byte(std::string_view text, std::size_t index) {
  return format_position(position_of_byte(text, index + 1));
}

}  // namespace

bool check_json_limits(std::string_view text, const JsonLimits& limits, Diagnostics& diagnostics) {
  if (text.size() > limits.max_bytes) {
    diagnostics.error(DiagnosticKind::Limit, "", "the file is larger than the limit of " + std::to_string(limits.max_bytes) + " bytes");
    return false;
  }
  std::size_t depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      const std::size_t open = i;
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      if (i >= text.size()) return true;  // unterminated: the parser says where
      std::size_t next = i + 1;
      while (next < text.size() && is_json_space(text[next])) ++next;
      const std::size_t key_bytes = i - open - 1;
      if (next < text.size() && text[next] == ':' && key_bytes > limits.max_key_bytes) {
        diagnostics.error(DiagnosticKind::Limit, at_byte(text, open), "a key of " + std::to_string(key_bytes) +
                                                   " bytes is longer than the limit of " +
                                                   std::to_string(limits.max_key_bytes) + " bytes");
        return false;
      }
    } else if (c == '[' || c == '{') {
      if (++depth > limits.max_depth) {
        diagnostics.error(DiagnosticKind::Limit, at_byte(text, i), "arrays and objects are nested deeper than the limit of " +
                                                std::to_string(limits.max_depth) + " levels");
        return false;
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return true;
}

}  // namespace utx::graph
