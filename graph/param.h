#pragma once
// Typed node parameters: declared once (name, kind, default, range or choices, doc) and validated
// from the pipeline file before any work starts.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace utx::graph {

enum class ParamKind { Bool, Int, Float, String, Enum, IntArray, FloatArray, StringArray };

const char* to_string(ParamKind kind);

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Float;
  nlohmann::json default_value;
  std::optional<double> min;  // inclusive; for arrays it bounds every element
  std::optional<double> max;
  std::vector<std::string> choices;  // Enum only
  std::string doc;                   // one line
  // A parameter that does not change the node's result (e.g. a cache size) is left out of cache keys.
  bool affects_result = true;

  static ParamSpec boolean(std::string name, bool def, std::string doc);
  static ParamSpec integer(std::string name, std::int64_t def, std::optional<double> min,
                           std::optional<double> max, std::string doc);
  static ParamSpec real(std::string name, double def, std::optional<double> min, std::optional<double> max,
                        std::string doc);
  static ParamSpec string(std::string name, std::string def, std::string doc);
  static ParamSpec choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc);
  static ParamSpec int_array(std::string name, std::vector<std::int64_t> def, std::string doc);
  static ParamSpec float_array(std::string name, std::vector<double> def, std::string doc);
  static ParamSpec string_array(std::string name, std::vector<std::string> def, std::string doc);
  ParamSpec& not_affecting_result() {
    affects_result = false;
    return *this;
  }
};

// Returns an empty string when `value` is acceptable for `spec`, else what is wrong with it.
std::string check_param_value(const ParamSpec& spec, const nlohmann::json& value);

// The names a node read from its Params, for the test that finds parameters declared but never
// read. Only tests pass one; a run reads without a log.
struct ParamReadLog {
  std::set<std::string> names;
};

// The validated parameter values of one node instance (defaults filled in). Reading a name the
// node did not declare is a programming error and throws std::logic_error.
class Params {
 public:
  Params() = default;
  explicit Params(nlohmann::json values, ParamReadLog* read_log = nullptr)
      : values_(std::move(values)), read_log_(read_log) {}

  bool get_bool(const std::string& name) const;
  std::int64_t get_int(const std::string& name) const;
  double get_float(const std::string& name) const;
  std::string get_string(const std::string& name) const;  // String and Enum
  std::vector<std::int64_t> get_int_array(const std::string& name) const;
  std::vector<double> get_float_array(const std::string& name) const;
  std::vector<std::string> get_string_array(const std::string& name) const;

  const nlohmann::json& json() const { return values_; }

 private:
  const nlohmann::json& at(const std::string& name) const;
  nlohmann::json values_ = nlohmann::json::object();
  ParamReadLog* read_log_ = nullptr;
};

}  // namespace utx::graph
