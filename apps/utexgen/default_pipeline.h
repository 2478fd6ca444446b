#pragma once
// The default pipeline (pipelines/utexgen.json), compiled in so `utexgen run` needs no file.

#include <string_view>

namespace utx::app {

std::string_view default_pipeline_json();

}  // namespace utx::app
