#include "graph/diagnostics.h"

namespace utx::graph {

std::string Diagnostics::format(const std::string& origin) const {
  std::string text;
  for (const auto& d : items_) {
    text += origin;
    if (!d.location.empty()) text += (text.empty() ? "" : ": ") + d.location;
    text += ": error: " + d.message + "\n";
  }
  if (not_kept_ > 0)
    text += origin + ": error: " + std::to_string(not_kept_) + " more problem(s), not listed (only the first " +
            std::to_string(kMaxKept) + " are)\n";
  return text;
}

}  // namespace utx::graph
