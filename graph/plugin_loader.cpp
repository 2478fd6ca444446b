#include "graph/plugin_loader.h"

#include <dlfcn.h>

#include <algorithm>

#include "graph/plugin_api.h"

namespace utx::graph {

void PluginLoader::load(const std::filesystem::path& file, Registry& registry) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw PluginError(file.string() + ": plugin file not found");
  const std::filesystem::path canonical = std::filesystem::canonical(file, ec);
  if (ec) throw PluginError(file.string() + ": " + ec.message());
  for (const auto& p : loaded_)
    if (p.file == canonical) return;

  dlerror();
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw PluginError(file.string() + ": cannot load plugin: " + (why ? why : "unknown dlopen error"));
  }
  // A failed plugin is closed again; a loaded one never is (its code backs registered nodes).
  auto fail = [&](const std::string& why) {
    dlclose(handle);
    throw PluginError(file.string() + ": " + why);
  };
  dlerror();
  void* symbol = dlsym(handle, kPluginEntryPoint);
  if (symbol == nullptr)
    fail(std::string("not a utexgen plugin: missing entry point '") + kPluginEntryPoint +
         "' (declare it with UTEXGEN_PLUGIN)");
  const PluginInfo* info = reinterpret_cast<PluginEntryFn>(symbol)();
  if (info == nullptr) fail("entry point returned no plugin information");
  if (info->abi_version != kPluginAbiVersion)
    fail("plugin ABI mismatch: built for ABI " + std::to_string(info->abi_version) + ", this utexgen has ABI " +
         std::to_string(kPluginAbiVersion));
  if (info->register_nodes == nullptr) fail("plugin has no register function");
  const std::string name = info->name ? info->name : canonical.stem().string();
  try {
    info->register_nodes(registry);
  } catch (const std::exception& e) {
    // Its descriptors may already be in the registry: keep the library loaded.
    throw PluginError(file.string() + ": plugin '" + name + "' failed to register: " + e.what());
  }
  loaded_.push_back({canonical, name});
}

void PluginLoader::load_directory(const std::filesystem::path& dir, Registry& registry, Diagnostics& diagnostics) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".so") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      load(f, registry);
    } catch (const PluginError& e) {
      diagnostics.error(DiagnosticKind::Plugin, f.string(), e.what());
    }
  }
}

std::vector<std::filesystem::path> plugin_search_dirs(const std::vector<std::filesystem::path>& cli_dirs,
                                                      const char* env_value,
                                                      const std::filesystem::path& executable) {
  std::vector<std::filesystem::path> dirs = cli_dirs;
  if (env_value != nullptr) {
    std::string value = env_value;
    std::size_t start = 0;
    while (start <= value.size()) {
      const std::size_t colon = std::min(value.find(':', start), value.size());
      if (colon > start) dirs.emplace_back(value.substr(start, colon - start));
      start = colon + 1;
    }
  }
  if (!executable.empty()) dirs.push_back(executable.parent_path().parent_path() / "plugins");
  return dirs;
}

std::filesystem::path current_executable() {
  std::error_code ec;
  auto path = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path{} : path;
}

}  // namespace utx::graph
