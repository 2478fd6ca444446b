#pragma once
// Turns nlohmann's byte offsets into the line/column an editor shows.

#include <cstddef>
#include <string>
#include <string_view>

namespace utx::graph {

struct TextPosition {
  std::size_t line = 1;    // 1-based
  std::size_t column = 1;  // 1-based, in bytes
};

// `offset` counts bytes read, as json::parse_error::byte does (1 = the first byte was read).
TextPosition position_of_byte(std::string_view text, std::size_t offset);

std::string format_position(const TextPosition& position);  // "line 3, column 7"

// Appends one reference token to a JSON pointer, escaping '~' and '/' (RFC 6901).
std::string pointer_append(const std::string& pointer, std::string_view token);

}  // namespace utx::graph
