#include "graph/pipeline_json.h"

#include <fstream>
#include <set>
#include <vector>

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

}  // namespace

std::optional<nlohmann::json> parse_pipeline_json(std::string_view text, Diagnostics& diagnostics) {
  if (!check_json_limits(text, kPipelineLimits, diagnostics)) return std::nullopt;
  DuplicateKeyFinder duplicates(diagnostics);
  json::sax_parse(text.begin(), text.end(), &duplicates);
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    diagnostics.error(DiagnosticKind::Syntax, format_position(position_of_byte(text, e.byte)),
                      "invalid JSON: " + parse_error_reason(e));
  } catch (const json::exception& e) {  // a number too large for a double: "1e999"
    diagnostics.error(DiagnosticKind::Syntax, "", "invalid JSON: " + exception_reason(e));
  }
  return std::nullopt;
}

std::optional<std::string> read_pipeline_bytes(const std::filesystem::path& file, Diagnostics& diagnostics) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    diagnostics.error(DiagnosticKind::Io, "", "cannot read the file");
    return std::nullopt;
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
    return std::nullopt;
  }
  return text;
}

}  // namespace utx::graph
