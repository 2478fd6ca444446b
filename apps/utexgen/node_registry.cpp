#include "apps/utexgen/node_registry.h"

#include <cstdlib>

#include "nodes/builtin.h"

namespace utx::app {

NodeRegistry::NodeRegistry(const std::vector<std::string>& plugin_dirs) {
  nodes::register_builtin_nodes(registry_);
  std::vector<std::filesystem::path> dirs(plugin_dirs.begin(), plugin_dirs.end());
  search_dirs_ = graph::plugin_search_dirs(dirs, std::getenv("UTEXGEN_PLUGIN_PATH"), graph::current_executable());
}

void NodeRegistry::load_plugins(graph::Diagnostics& diagnostics) {
  for (const auto& dir : search_dirs_) plugins_.load_directory(dir, registry_, diagnostics);
}

}  // namespace utx::app
