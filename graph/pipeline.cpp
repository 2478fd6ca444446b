#include "graph/pipeline.h"

#include <optional>
#include <set>

#include "graph/edit_distance.h"
#include "graph/json_location.h"
#include "graph/pipeline_extends.h"
#include "graph/pipeline_json.h"

namespace utx::graph {

namespace {

using nlohmann::json;

std::string unknown_key_message(const std::string& what, const std::string& key,
                                const std::vector<std::string>& allowed, SuggestionBudget& suggestions) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  return "unknown " + what + " '" + key + "'" + suggestions.did_you_mean(key, allowed) + "; allowed: " + list;
}

void parse_node(const std::string& name, const json& value, const std::string& pointer, PipelineDocument& doc,
                Diagnostics& diagnostics, SuggestionBudget& suggestions) {
  if (!value.is_object()) {
    diagnostics.error(DiagnosticKind::Structure, pointer, "node '" + name + "' must be an object");
    return;
  }
  static const std::vector<std::string> kNodeKeys = {"type", "impl", "params", "inputs", "doc"};
  PipelineNodeDoc node;
  for (const auto& [key, item] : value.items()) {
    const std::string at = pointer_append(pointer, key);
    if (key == "type" || key == "impl" || key == "doc") {
      if (!item.is_string()) {
        diagnostics.error(DiagnosticKind::Structure, at, "'" + key + "' must be a string");
        continue;
      }
      if (key == "type" && item.get_ref<const std::string&>().empty()) {
        diagnostics.error(DiagnosticKind::Structure, at, "'type' must be a non-empty string");
        continue;
      }
      if (key == "type") node.type = item.get<std::string>();
      if (key == "impl") node.impl = item.get<std::string>();
    } else if (key == "params") {
      if (item.is_object()) node.params = item;
      else diagnostics.error(DiagnosticKind::Structure, at, "'params' must be an object");
    } else if (key == "inputs") {
      if (!item.is_object()) {
        diagnostics.error(DiagnosticKind::Structure, at, "'inputs' must be an object mapping port to \"source\" or \"node.port\"");
        continue;
      }
      for (const auto& [port, connection] : item.items()) {
        if (connection.is_string()) node.inputs[port] = connection.get<std::string>();
        else diagnostics.error(DiagnosticKind::Structure, pointer_append(at, port), "a connection must be a string (\"source\" or \"node.port\")");
      }
    } else {
      diagnostics.error(DiagnosticKind::Structure, at, unknown_key_message("node key", key, kNodeKeys, suggestions));
    }
  }
  if (!value.contains("type")) diagnostics.error(DiagnosticKind::Structure, pointer, "node '" + name + "' has no 'type'");
  doc.nodes[name] = std::move(node);
}

}  // namespace

std::optional<ParamOverride> parse_override(const std::string& text, Diagnostics& diagnostics) {
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq) {
    diagnostics.error(DiagnosticKind::Structure, "--set " + text, "expected NODE.PARAM=VALUE");
    return std::nullopt;
  }
  ParamOverride o;
  o.node = text.substr(0, dot);
  o.param = text.substr(dot + 1, eq - dot - 1);
  const std::string value = text.substr(eq + 1);
  o.value = json::parse(value, nullptr, /*allow_exceptions=*/false);
  if (o.value.is_discarded()) o.value = value;  // bare words are strings: --set bake.format=png
  return o;
}

PipelineDocument parse_pipeline_text(std::string_view text, const std::filesystem::path& base_dir,
                                     Diagnostics& diagnostics) {
  PipelineDocument doc;
  doc.base_dir = base_dir;
  std::optional<json> parsed = parse_pipeline_json(text, diagnostics);
  if (!parsed) return doc;
  if (!parsed->is_object()) {
    diagnostics.error(DiagnosticKind::Structure, "", "a pipeline must be a JSON object");
    return doc;
  }
  std::optional<json> resolved = resolve_extends(std::move(*parsed), base_dir, diagnostics);
  if (!resolved) return doc;  // a base that cannot be read leaves nothing worth checking
  const json& root = *resolved;
  SuggestionBudget suggestions;
  static const std::vector<std::string> kTopKeys = {"name",    "doc",   "extends", "plugins", "on_error",
                                                    "max_tiles_in_flight", "nodes"};
  for (const auto& [key, value] : root.items()) {
    const std::string at = pointer_append("", key);
    if (key == "name" || key == "doc") {
      if (!value.is_string()) diagnostics.error(DiagnosticKind::Structure, at, "'" + key + "' must be a string");
      else if (key == "name") doc.name = value.get<std::string>();
    } else if (key == "plugins") {
      if (!value.is_array()) {
        diagnostics.error(DiagnosticKind::Structure, at, "'plugins' must be an array of paths");
        continue;
      }
      for (std::size_t i = 0; i < value.size(); ++i) {
        if (value[i].is_string()) doc.plugins.push_back(value[i].get<std::string>());
        else diagnostics.error(DiagnosticKind::Structure, pointer_append(at, std::to_string(i)), "a plugin must be a path string");
      }
    } else if (key == "on_error") {
      if (value == "continue") doc.on_error = OnError::Continue;
      else if (value == "stop") doc.on_error = OnError::Stop;
      else diagnostics.error(DiagnosticKind::Structure, at, "'on_error' must be \"continue\" or \"stop\" (got " + value.dump() + ")");
    } else if (key == "max_tiles_in_flight") {
      if (value.is_number_integer() && value.get<std::int64_t>() >= 1 && value.get<std::int64_t>() <= 1 << 20)
        doc.max_tiles_in_flight = value.get<int>();
      else diagnostics.error(DiagnosticKind::Structure, at, "'max_tiles_in_flight' must be an integer >= 1 (got " + value.dump() + ")");
    } else if (key == "nodes") {
      if (!value.is_object()) {
        diagnostics.error(DiagnosticKind::Structure, at, "'nodes' must be an object mapping node name to node");
        continue;
      }
      for (const auto& [name, node] : value.items())
        parse_node(name, node, pointer_append(at, name), doc, diagnostics, suggestions);
    } else {
      diagnostics.error(DiagnosticKind::Structure, at, unknown_key_message("key", key, kTopKeys, suggestions));
    }
  }
  if (!root.contains("nodes")) diagnostics.error(DiagnosticKind::Structure, "", "a pipeline needs a 'nodes' object");
  return doc;
}

PipelineDocument read_pipeline_file(const std::filesystem::path& file, Diagnostics& diagnostics) {
  std::optional<std::string> text = read_pipeline_bytes(file, diagnostics);
  if (!text) {
    PipelineDocument doc;
    doc.base_dir = file.parent_path();
    return doc;
  }
  return parse_pipeline_text(*text, file.parent_path(), diagnostics);
}

const PipelineNode* Pipeline::find(const std::string& node_name) const {
  for (const auto& n : nodes)
    if (n.name == node_name) return &n;
  return nullptr;
}

const RunSource* Pipeline::find_source(const std::string& source_name) const {
  for (const auto& s : sources)
    if (s.name == source_name) return &s;
  return nullptr;
}

}  // namespace utx::graph
