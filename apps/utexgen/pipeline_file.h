#pragma once
// graph::load_pipeline for a file named on the command line, with what the command line can get
// wrong checked first (a folder, a missing file) and any exception of the JSON library kept as a
// diagnostic rather than an abort (a number such as 1e999 overflows a double while parsing).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graph/pipeline_load.h"

namespace utx::app {

class NodeRegistry;

std::optional<graph::Pipeline> load_pipeline_file(const std::filesystem::path& file, NodeRegistry& nodes,
                                                  const std::vector<std::string>& overrides,
                                                  graph::Diagnostics& diagnostics);

}  // namespace utx::app
