#pragma once
// Loads plugins (shared libraries exporting `utexgen_plugin`, see plugin_api.h) into a Registry.
// A plugin that cannot be loaded is an error naming the file and the reason, never skipped.
// Loaded libraries stay loaded for the life of the process: the registry holds their code.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "graph/diagnostics.h"
#include "graph/registry.h"

namespace utx::graph {

class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LoadedPlugin {
  std::filesystem::path file;  // canonical
  std::string name;
};

class PluginLoader {
 public:
  // Throws PluginError "<file>: <why>" (not found, dlerror text, missing entry point, ABI
  // mismatch, registration failure). Loading the same file again does nothing.
  void load(const std::filesystem::path& file, Registry& registry);

  // Loads every "*.so" directly inside `dir`, in name order; each failure becomes a diagnostic
  // located at the file. A missing directory is not an error (search paths are optional).
  void load_directory(const std::filesystem::path& dir, Registry& registry, Diagnostics& diagnostics);

  const std::vector<LoadedPlugin>& loaded() const { return loaded_; }

 private:
  std::vector<LoadedPlugin> loaded_;
};

// Where plugins are looked for, in order: the --plugin-dir values, then the colon-separated
// UTEXGEN_PLUGIN_PATH (`env_value`, may be null), then <dir of executable>/../plugins.
std::vector<std::filesystem::path> plugin_search_dirs(const std::vector<std::filesystem::path>& cli_dirs,
                                                      const char* env_value,
                                                      const std::filesystem::path& executable);

// The running executable (/proc/self/exe), or empty when unknown.
std::filesystem::path current_executable();

}  // namespace utx::graph
