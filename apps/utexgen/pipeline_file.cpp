#include "apps/utexgen/pipeline_file.h"

#include <nlohmann/json.hpp>

#include "apps/utexgen/node_registry.h"
#include "nodes/common/run_sources.h"

namespace utx::app {

std::optional<graph::Pipeline> load_pipeline_file(const std::filesystem::path& file, NodeRegistry& nodes,
                                                  const std::vector<std::string>& overrides,
                                                  graph::Diagnostics& diagnostics) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) {
    diagnostics.error(graph::DiagnosticKind::Io, "", "the file does not exist");
    return std::nullopt;
  }
  if (std::filesystem::is_directory(status)) {
    diagnostics.error(graph::DiagnosticKind::Io, "", "is a folder, not a pipeline file");
    return std::nullopt;
  }
  try {
    return graph::load_pipeline(file, nodes.registry(), nodes.plugins(), utx::nodes::texturing_run_sources(), overrides, diagnostics);
  } catch (const nlohmann::json::exception& e) {
    // e.g. out_of_range 406 "number overflow parsing '1e999'": the parser reports it by exception.
    diagnostics.error(graph::DiagnosticKind::Syntax, "", std::string("invalid JSON: ") + e.what());
    return std::nullopt;
  }
}

}  // namespace utx::app
