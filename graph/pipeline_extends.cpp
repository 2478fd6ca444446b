#include "graph/pipeline_extends.h"

#include <algorithm>
#include <string>
#include <system_error>
#include <vector>

#include "graph/json_location.h"
#include "graph/pipeline_json.h"

namespace utx::graph {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Entry by entry, null removing an entry: "params" and "inputs" of a node both merge this way.
void merge_entries(json& base, const json& patch) {
  for (const auto& [key, value] : patch.items()) {
    if (value.is_null()) base.erase(key);
    else base[key] = value;
  }
}

void merge_node(json& base_node, const json& node) {
  for (const auto& [key, value] : node.items()) {
    const bool entries = (key == "params" || key == "inputs") && value.is_object() && base_node.contains(key) &&
                         base_node[key].is_object();
    if (entries) merge_entries(base_node[key], value);
    else base_node[key] = value;
  }
}

// A node of another type is another node: its base's parameters and inputs would not fit it.
bool same_node_type(const json& base_node, const json& node) {
  if (!base_node.is_object() || !node.is_object()) return false;
  if (!node.contains("type")) return true;
  return base_node.contains("type") && base_node["type"] == node["type"];
}

void merge_nodes(json& nodes, const json& patch, const fs::path& base_file, Diagnostics& diagnostics) {
  for (const auto& [name, node] : patch.items()) {
    const auto found = nodes.find(name);
    if (node.is_null()) {
      if (found == nodes.end())
        diagnostics.error(DiagnosticKind::UnknownNode, pointer_append("/nodes", name),
                          "node '" + name + "' is removed (null) but '" + base_file.string() + "' has no such node");
      else nodes.erase(found);
    } else if (found != nodes.end() && same_node_type(*found, node)) {
      merge_node(*found, node);
    } else {
      nodes[name] = node;
    }
  }
}

json merged(json base, const json& root, const fs::path& base_file, Diagnostics& diagnostics) {
  for (const auto& [key, value] : root.items()) {
    if (key == "extends") continue;
    const bool both_objects = value.is_object() && base.contains(key) && base[key].is_object();
    const bool both_arrays = value.is_array() && base.contains(key) && base[key].is_array();
    if (key == "nodes" && both_objects) {
      merge_nodes(base[key], value, base_file, diagnostics);
    } else if (key == "plugins" && both_arrays) {
      for (const auto& plugin : value) base[key].push_back(plugin);
    } else {
      base[key] = value;
    }
  }
  return base;
}

// The base's plugins are relative to the base's folder, the extending file's to its own: once in
// one document, the base's must no longer depend on where they were written.
void anchor_plugins(json& base, const fs::path& base_folder) {
  if (!base.contains("plugins") || !base["plugins"].is_array()) return;
  for (auto& plugin : base["plugins"]) {
    if (!plugin.is_string()) continue;
    const fs::path written = plugin.get<std::string>();
    if (written.is_relative()) plugin = fs::absolute(base_folder / written).lexically_normal().string();
  }
}

fs::path identity_of(const fs::path& file) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(file, ec);
  return ec ? fs::absolute(file).lexically_normal() : canonical;
}

std::optional<json> resolve(json root, const fs::path& base_dir, Diagnostics& diagnostics,
                            std::vector<fs::path>& chain) {
  const auto extends = root.find("extends");
  if (extends == root.end()) return root;
  if (!extends->is_string() || extends->get_ref<const std::string&>().empty()) {
    diagnostics.error(DiagnosticKind::Structure, "/extends", "'extends' must be the path of a pipeline file (a string)");
    return std::nullopt;
  }
  const fs::path written = extends->get<std::string>();
  const fs::path file = written.is_absolute() ? written : base_dir / written;
  const fs::path identity = identity_of(file);
  if (std::find(chain.begin(), chain.end(), identity) != chain.end()) {
    std::string path;
    for (const auto& f : chain) path += f.string() + " -> ";
    diagnostics.error(DiagnosticKind::Cycle, "/extends", "'" + file.string() + "' extends itself: " + path + identity.string());
    return std::nullopt;
  }
  if (static_cast<int>(chain.size()) >= kMaxExtendsDepth) {
    diagnostics.error(DiagnosticKind::Limit, "/extends",
                      "pipelines extend each other deeper than the limit of " + std::to_string(kMaxExtendsDepth) +
                          " files");
    return std::nullopt;
  }
  chain.push_back(identity);

  Diagnostics base_problems;
  std::optional<json> base;
  if (auto text = read_pipeline_bytes(file, base_problems)) base = parse_pipeline_json(*text, base_problems);
  if (base && !base->is_object()) {
    base_problems.error(DiagnosticKind::Structure, "", "a pipeline must be a JSON object");
    base.reset();
  }
  if (base) base = resolve(std::move(*base), file.parent_path(), base_problems, chain);
  for (const auto& problem : base_problems.items())
    diagnostics.error(problem.kind, "/extends",
                      "in '" + file.string() + "'" + (problem.location.empty() ? "" : " at " + problem.location) + ": " +
                          problem.message);
  if (!base || base_problems.size() > 0) return std::nullopt;
  anchor_plugins(*base, file.parent_path());
  return merged(std::move(*base), root, file, diagnostics);
}

}  // namespace

std::optional<json> resolve_extends(json root, const fs::path& base_dir, Diagnostics& diagnostics) {
  std::vector<fs::path> chain;
  return resolve(std::move(root), base_dir, diagnostics, chain);
}

}  // namespace utx::graph
