#pragma once
// A pipeline file's text to JSON, every problem in `diagnostics`: the size and nesting bounds
// (graph/json_limits.h), repeated keys (which nlohmann would keep silently) and syntax. Shared by
// the pipeline parser and by the files a pipeline extends.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "graph/diagnostics.h"

namespace utx::graph {

// nullopt when the text exceeds a bound or is not JSON; repeated keys are reported, and the
// document (with the last of each) still returned.
std::optional<nlohmann::json> parse_pipeline_json(std::string_view text, Diagnostics& diagnostics);

// The file's bytes, read only up to one chunk past the size limit; nullopt (an Io problem) when
// it cannot be read.
std::optional<std::string> read_pipeline_bytes(const std::filesystem::path& file, Diagnostics& diagnostics);

}  // namespace utx::graph
