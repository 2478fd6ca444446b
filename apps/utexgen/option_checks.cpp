#include "apps/utexgen/option_checks.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace utx::app {
namespace {

std::string as_typed(const std::string& value) {
  constexpr std::size_t kShown = 24;
  return "'" + (value.size() > kShown ? value.substr(0, kShown) + "...' (" + std::to_string(value.size()) + " characters)"
                                      : value + "'");
}

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Parses a whole number; false when `text` is not one or does not fit a long long.
bool parse_whole(const std::string& text, long long& out) {
  if (text.empty() || text.size() > 19) return false;
  std::size_t i = text[0] == '-' ? 1 : 0;
  if (i == text.size()) return false;
  for (std::size_t k = i; k < text.size(); ++k)
    if (text[k] < '0' || text[k] > '9') return false;
  errno = 0;
  out = std::strtoll(text.c_str(), nullptr, 10);
  return errno == 0;
}

}  // namespace

CLI::Validator whole_number(long long lo, long long hi) {
  const std::string range = "from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& value) -> std::string {
        long long v = 0;
        if (!parse_whole(value, v) || v < lo || v > hi) return "must be a whole number " + range + ", not " + as_typed(value);
        return {};
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator real_number(double lo, double hi) {
  const std::string range = "from " + number_text(lo) + " to " + number_text(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& value) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double v = value.size() > 64 ? NAN : std::strtod(value.c_str(), &end);
        if (value.empty() || end == nullptr || *end != '\0' || errno != 0 || !std::isfinite(v) || v < lo || v > hi)
          return "must be a number " + range + ", not " + as_typed(value);
        return {};
      },
      "NUMBER in [" + number_text(lo) + ", " + number_text(hi) + "]");
}

CLI::Validator holdout_count() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        long long v = 0;
        if (!parse_whole(value, v) || v < 0 || v == 1 || v > 1000)
          return "must be 0 (off) or a whole number from 2 to 1000 (every K-th photo is held out; 1 would hold out all "
                 "of them), not " + as_typed(value);
        return {};
      },
      "K (0 or 2..1000)");
}

}  // namespace utx::app
