#pragma once
// A pipeline: named node instances, their type, impl and parameters, and the wiring of their ports.
// Loading is two steps, both collecting every problem before returning (Diagnostics):
//   1. parse_pipeline_text / read_pipeline_file: JSON syntax and the file's structure;
//   2. validate_pipeline: everything that needs the registry (types, impls, parameters, ports,
//      connections, cycles) and yields the executable Pipeline, nodes in dependency order.
// load_pipeline (plugin_loader.h) does both and loads the plugins the file names in between.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "graph/diagnostics.h"
#include "graph/node.h"
#include "graph/registry.h"

namespace utx::graph {

// A packet the caller of the executor provides, referred to in the file by its bare name
// ("inputs": {"scene": "scene"}). Global sources are given once per run, per-tile ones per tile.
struct RunSource {
  std::string name;
  std::string type;  // PortTypeName of the packet
  Scope scope = Scope::Global;
};
using RunSources = std::vector<RunSource>;

enum class OnError { Continue, Stop };

inline constexpr int kDefaultTilesInFlight = 2;

// The file as written (after structural checks), before the registry is consulted.
struct PipelineNodeDoc {
  std::string type;
  std::string impl;  // empty: the type's default
  nlohmann::json params = nlohmann::json::object();
  std::map<std::string, std::string> inputs;  // port -> "source" or "node.port"
};

struct PipelineDocument {
  std::string name;
  std::vector<std::string> plugins;  // as written, relative to base_dir
  OnError on_error = OnError::Continue;
  int max_tiles_in_flight = kDefaultTilesInFlight;
  std::map<std::string, PipelineNodeDoc> nodes;
  std::filesystem::path base_dir;  // folder of the file; plugins are relative to it
};

// `--set NODE.PARAM=VALUE`: VALUE is parsed as JSON, else taken as a string. PARAM `impl` chooses
// the node's implementation instead (`--set graph_cut_select.impl=icm`).
struct ParamOverride {
  std::string node;
  std::string param;
  nlohmann::json value;
  std::string location() const { return "--set " + node + "." + param; }
};

// Appends to `diagnostics` and returns nullopt when `text` is malformed.
std::optional<ParamOverride> parse_override(const std::string& text, Diagnostics& diagnostics);

PipelineDocument parse_pipeline_text(std::string_view text, const std::filesystem::path& base_dir,
                                     Diagnostics& diagnostics);
PipelineDocument read_pipeline_file(const std::filesystem::path& file, Diagnostics& diagnostics);

// Where one input port's packet comes from.
struct Connection {
  bool from_source = false;  // a RunSource, else another node's output
  std::string node;          // source name, or producing node instance
  std::string port;          // producing node's output port (empty for a source)
  std::string text() const { return from_source ? node : node + "." + port; }
};

struct PipelineNode {
  std::string name;
  const NodeDescriptor* descriptor = nullptr;  // into the Registry; valid while it is unchanged
  Params params;                                // every declared parameter, defaults filled in
  std::map<std::string, Connection> inputs;     // connected ports only
  Scope scope() const { return descriptor->scope; }
};

struct Pipeline {
  std::string name;
  OnError on_error = OnError::Continue;
  int max_tiles_in_flight = kDefaultTilesInFlight;
  RunSources sources;
  std::vector<PipelineNode> nodes;  // dependency order (ties by name): producers before consumers
  // What validation left out without it being an error ("location: text"), for the caller to
  // show: parameters of another implementation of the node's type than the one chosen.
  std::vector<std::string> notes;

  const PipelineNode* find(const std::string& name) const;
  const RunSource* find_source(const std::string& name) const;
};

std::optional<Pipeline> validate_pipeline(const PipelineDocument& document, const Registry& registry,
                                          const RunSources& sources, const std::vector<ParamOverride>& overrides,
                                          Diagnostics& diagnostics);

}  // namespace utx::graph
