#include "graph/diagnostics.h"

namespace utx::graph {

std::string Diagnostics::format(const std::string& origin) const {
  std::string text;
  for (const auto& d : items_) {
    text += origin;
    if (!d.location.empty()) text += (text.empty() ? "" : ": ") + d.location;
    text += ": error: " + d.message + "\n";
  }
  return text;
}

}  // namespace utx::graph
