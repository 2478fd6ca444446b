#pragma once
// The whole way from a pipeline file to an executable Pipeline: read and check the file, load the
// plugins it names (relative to the file), parse the --set overrides, validate. Every problem of
// every step ends up in `diagnostics`; nullopt when there is any.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graph/pipeline.h"
#include "graph/plugin_loader.h"

namespace utx::graph {

std::optional<Pipeline> load_pipeline(const std::filesystem::path& file, Registry& registry, PluginLoader& plugins,
                                      const RunSources& sources, const std::vector<std::string>& set_overrides,
                                      Diagnostics& diagnostics);

// The same for text already in memory (tests); `base_dir` resolves plugin paths.
std::optional<Pipeline> load_pipeline_text(std::string_view text, const std::filesystem::path& base_dir,
                                           Registry& registry, PluginLoader& plugins, const RunSources& sources,
                                           const std::vector<std::string>& set_overrides, Diagnostics& diagnostics);

}  // namespace utx::graph
