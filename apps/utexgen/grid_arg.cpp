#include "apps/utexgen/grid_arg.h"

#include <exception>

namespace utx::app {

bool parse_grid(const std::string& text, int& nx, int& ny) {
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos) return false;
  try {
    std::size_t used_x = 0, used_y = 0;
    nx = std::stoi(text.substr(0, x), &used_x);
    ny = std::stoi(text.substr(x + 1), &used_y);
    return used_x == x && used_y == text.size() - x - 1;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace utx::app
