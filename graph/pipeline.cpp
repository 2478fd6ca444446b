#include "graph/pipeline.h"

#include <fstream>
#include <optional>
#include <set>

#include "graph/edit_distance.h"
#include "graph/json_limits.h"
#include "graph/json_location.h"

namespace utx::graph {

namespace {

using nlohmann::json;

// nlohmann keeps the last of duplicate keys silently, so a SAX pass over the text sees every key
// first and reports repeats. (Its parser callback would too, but nlohmann then scans the parent
// container at the end of every child, which is quadratic in the number of nodes.) A container's
// JSON pointer is only built when a repeat inside it is reported: building it for every container
// would cost the depth times the key lengths per container.
class DuplicateKeyFinder final : public nlohmann::json_sax<json> {
 public:
  explicit DuplicateKeyFinder(Diagnostics& diagnostics) : diagnostics_(diagnostics) {}

  bool null() override { return element_done(); }
  bool boolean(bool) override { return element_done(); }
  bool number_integer(number_integer_t) override { return element_done(); }
  bool number_unsigned(number_unsigned_t) override { return element_done(); }
  bool number_float(number_float_t, const string_t&) override { return element_done(); }
  bool string(string_t&) override { return element_done(); }
  bool binary(binary_t&) override { return element_done(); }
  bool start_object(std::size_t) override { return open(true); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& key) override {
    on_key(key);
    return true;
  }
  // The syntax error is reported by the parse that builds the document.
  bool parse_error(std::size_t, const std::string&, const json::exception&) override { return false; }

 private:
  struct Frame {
    bool is_object = false;
    std::string token;                   // this container's key or index in its parent
    std::optional<std::string> pointer;  // built on first use
    std::set<std::string> keys;
    std::string last_key;
    std::size_t next_index = 0;
  };

  bool open(bool is_object) {
    Frame frame;
    frame.is_object = is_object;
    if (!frames_.empty()) {
      const Frame& parent = frames_.back();
      frame.token = parent.is_object ? parent.last_key : std::to_string(parent.next_index);
    } else {
      frame.pointer = "";
    }
    frames_.push_back(std::move(frame));
    return true;
  }
  bool close() {
    frames_.pop_back();
    return element_done();
  }
  const std::string& pointer_of(std::size_t index) {
    Frame& frame = frames_[index];
    if (!frame.pointer) frame.pointer = pointer_append(pointer_of(index - 1), frame.token);
    return *frame.pointer;
  }
  bool element_done() {
    if (!frames_.empty() && !frames_.back().is_object) ++frames_.back().next_index;
    return true;
  }
  void on_key(const std::string& key) {
    Frame& frame = frames_.back();
    frame.last_key = key;
    if (frame.keys.insert(key).second) return;
    if (diagnostics_.full()) {  // counted, not kept: a pointer as long as the depth is not worth building
      diagnostics_.error(DiagnosticKind::Structure, {}, {});
      return;
    }
    const std::string& pointer = pointer_of(frames_.size() - 1);
    if (pointer == "/nodes")
      diagnostics_.error(DiagnosticKind::Structure, pointer_append(pointer, key), "duplicate node name '" + key + "'");
    else
      diagnostics_.error(DiagnosticKind::Structure, pointer_append(pointer, key), "duplicate key '" + key + "'");
  }

  Diagnostics& diagnostics_;
  std::vector<Frame> frames_;
};

// nlohmann's message already names a position; we give our own, computed from the byte offset.
std::string parse_error_reason(const json::parse_error& e) {
  const std::string what = e.what();
  const auto column = what.find("column");
  const auto colon = what.find(": ", column == std::string::npos ? 0 : column);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

// Without the "[json.exception.out_of_range.406] " prefix.
std::string exception_reason(const json::exception& e) {
  const std::string what = e.what();
  const auto bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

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
  if (!check_json_limits(text, kPipelineLimits, diagnostics)) return doc;
  DuplicateKeyFinder duplicates(diagnostics);
  json::sax_parse(text.begin(), text.end(), &duplicates);
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    diagnostics.error(DiagnosticKind::Syntax, format_position(position_of_byte(text, e.byte)), "invalid JSON: " + parse_error_reason(e));
    return doc;
  } catch (const json::exception& e) {  // a number too large for a double: "1e999"
    diagnostics.error(DiagnosticKind::Syntax, "", "invalid JSON: " + exception_reason(e));
    return doc;
  }
  SuggestionBudget suggestions;
  if (!root.is_object()) {
    diagnostics.error(DiagnosticKind::Structure, "", "a pipeline must be a JSON object");
    return doc;
  }
  static const std::vector<std::string> kTopKeys = {"name", "doc", "plugins", "on_error", "max_tiles_in_flight",
                                                    "nodes"};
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
  PipelineDocument doc;
  doc.base_dir = file.parent_path();
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    diagnostics.error(DiagnosticKind::Io, "", "cannot read the file");
    return doc;
  }
  // Reading stops one chunk past the size limit: a huge file is reported without being read whole.
  std::string text;
  char chunk[1 << 16];
  while (text.size() <= kPipelineLimits.max_bytes && in) {
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) {
    diagnostics.error(DiagnosticKind::Io, "", "cannot read the file");
    return doc;
  }
  return parse_pipeline_text(text, file.parent_path(), diagnostics);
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
