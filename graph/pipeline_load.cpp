#include "graph/pipeline_load.h"

#include "graph/json_location.h"

namespace utx::graph {

namespace {

std::optional<Pipeline> finish_loading(const PipelineDocument& doc, Registry& registry, PluginLoader& plugins,
                                       const RunSources& sources, const std::vector<std::string>& set_overrides,
                                       Diagnostics& diagnostics) {
  for (std::size_t i = 0; i < doc.plugins.size(); ++i) {
    const std::filesystem::path path = std::filesystem::path(doc.plugins[i]).is_absolute()
                                           ? std::filesystem::path(doc.plugins[i])
                                           : doc.base_dir / doc.plugins[i];
    try {
      plugins.load(path, registry);
    } catch (const PluginError& e) {
      diagnostics.error(DiagnosticKind::Plugin, pointer_append("/plugins", std::to_string(i)), e.what());
    }
  }
  std::vector<ParamOverride> overrides;
  for (const auto& text : set_overrides)
    if (auto o = parse_override(text, diagnostics)) overrides.push_back(std::move(*o));
  const std::size_t errors_before = diagnostics.size();
  auto pipeline = validate_pipeline(doc, registry, sources, overrides, diagnostics);
  if (diagnostics.size() != errors_before || !diagnostics.empty()) return std::nullopt;
  return pipeline;
}

}  // namespace

std::optional<Pipeline> load_pipeline(const std::filesystem::path& file, Registry& registry, PluginLoader& plugins,
                                      const RunSources& sources, const std::vector<std::string>& set_overrides,
                                      Diagnostics& diagnostics) {
  const PipelineDocument doc = read_pipeline_file(file, diagnostics);
  if (!diagnostics.empty() && doc.nodes.empty()) return std::nullopt;  // unreadable or not JSON
  return finish_loading(doc, registry, plugins, sources, set_overrides, diagnostics);
}

std::optional<Pipeline> load_pipeline_text(std::string_view text, const std::filesystem::path& base_dir,
                                           Registry& registry, PluginLoader& plugins, const RunSources& sources,
                                           const std::vector<std::string>& set_overrides, Diagnostics& diagnostics) {
  const PipelineDocument doc = parse_pipeline_text(text, base_dir, diagnostics);
  if (!diagnostics.empty() && doc.nodes.empty()) return std::nullopt;
  return finish_loading(doc, registry, plugins, sources, set_overrides, diagnostics);
}

}  // namespace utx::graph
