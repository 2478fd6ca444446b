#include "scene/tile_id.h"

namespace utx::scene {
namespace {

constexpr const char* kAllowed = "allowed: A-Z a-z 0-9 _ - ., starting with a letter or digit";

bool is_letter_or_digit(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'); }

std::string describe(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x21 && u < 0x7f) return std::string("'") + c + "'";
  static const char* hex = "0123456789abcdef";
  return std::string("byte 0x") + hex[u >> 4] + hex[u & 15];
}

}  // namespace

std::string tile_id_problem(std::string_view id) {
  if (id.empty()) return "is empty";
  if (id.size() > kMaxTileIdLength)
    return "is " + std::to_string(id.size()) + " characters long (at most " + std::to_string(kMaxTileIdLength) + ")";
  if (!is_letter_or_digit(id.front())) return "starts with " + describe(id.front()) + " (" + kAllowed + ")";
  for (char c : id)
    if (!is_letter_or_digit(c) && c != '_' && c != '-' && c != '.') return "contains " + describe(c) + " (" + kAllowed + ")";
  return {};
}

}  // namespace utx::scene
