#pragma once
// Bounds a pipeline file must respect before it is parsed. A hostile file of nested arrays makes
// every per-container cost (JSON pointers, recursive copies and dumps) grow with the depth, and
// long keys lengthen every location that names them; with these bounds, parsing and validation
// stay linear in the file's size. docs/pipeline-format.md lists them.

#include <cstddef>
#include <string_view>

#include "graph/diagnostics.h"

namespace utx::graph {

struct JsonLimits {
  std::size_t max_bytes = 16u << 20;  // the whole file
  std::size_t max_depth = 64;         // arrays and objects inside each other
  std::size_t max_key_bytes = 256;    // an object key as written, between its quotes
};

inline constexpr JsonLimits kPipelineLimits{};

// Appends a diagnostic (with line and column where it has one) for the first bound `text` exceeds
// and returns false; true when it respects them all. Linear; text that is not JSON is left to the
// parser to report.
bool check_json_limits(std::string_view text, const JsonLimits& limits, Diagnostics& diagnostics);

}  // namespace utx::graph
