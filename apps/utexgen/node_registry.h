#pragma once
// The registry a command works with: every built-in node, plus the plugins found in the search
// path (--plugin-dir, UTEXGEN_PLUGIN_PATH, <install>/plugins).

#include <filesystem>
#include <string>
#include <vector>

#include "graph/diagnostics.h"
#include "graph/plugin_loader.h"
#include "graph/registry.h"

namespace utx::app {

class NodeRegistry {
 public:
  explicit NodeRegistry(const std::vector<std::string>& plugin_dirs);
  // Loads every plugin of the search path; failures become diagnostics naming the file.
  void load_plugins(graph::Diagnostics& diagnostics);

  graph::Registry& registry() { return registry_; }
  graph::PluginLoader& plugins() { return plugins_; }

 private:
  std::vector<std::filesystem::path> search_dirs_;
  graph::Registry registry_;
  graph::PluginLoader plugins_;
};

}  // namespace utx::app
