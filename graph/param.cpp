#include "graph/param.h"

#include <cmath>
#include <stdexcept>

namespace utx::graph {

const char* to_string(ParamKind kind) {
  switch (kind) {
    case ParamKind::Bool: return "bool";
    case ParamKind::Int: return "int";
    case ParamKind::Float: return "float";
    case ParamKind::String: return "string";
    case ParamKind::Enum: return "enum";
    case ParamKind::IntArray: return "int[]";
    case ParamKind::FloatArray: return "float[]";
    case ParamKind::StringArray: return "string[]";
  }
  return "?";
}

ParamSpec ParamSpec::boolean(std::string name, bool def, std::string doc) {
  return ParamSpec{std::move(name), ParamKind::Bool, def, {}, {}, {}, std::move(doc)};
}
ParamSpec ParamSpec::integer(std::string name, std::int64_t def, std::optional<double> min,
                             std::optional<double> max, std::string doc) {
  return ParamSpec{std::move(name), ParamKind::Int, def, min, max, {}, std::move(doc)};
}
ParamSpec ParamSpec::real(std::string name, double def, std::optional<double> min, std::optional<double> max,
                          std::string doc) {
  return ParamSpec{std::move(name), ParamKind::Float, def, min, max, {}, std::move(doc)};
}
ParamSpec ParamSpec::string(std::string name, std::string def, std::string doc) {
  return ParamSpec{std::move(name), ParamKind::String, std::move(def), {}, {}, {}, std::move(doc)};
}
ParamSpec ParamSpec::choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  return ParamSpec{std::move(name), ParamKind::Enum, std::move(def), {}, {}, std::move(choices), std::move(doc)};
}
ParamSpec ParamSpec::int_array(std::string name, std::vector<std::int64_t> def, std::string doc) {
  return ParamSpec{std::move(name), ParamKind::IntArray, std::move(def), {}, {}, {}, std::move(doc)};
}
ParamSpec ParamSpec::float_array(std::string name, std::vector<double> def, std::string doc) {
  return ParamSpec{std::move(name), ParamKind::FloatArray, std::move(def), {}, {}, {}, std::move(doc)};
}
ParamSpec ParamSpec::string_array(std::string name, std::vector<std::string> def, std::string doc) {
  return ParamSpec{std::move(name), ParamKind::StringArray, std::move(def), {}, {}, {}, std::move(doc)};
}

namespace {

std::string format_number(double v) {
  nlohmann::json j = v;
  if (std::floor(v) == v && std::fabs(v) < 1e15) j = static_cast<std::int64_t>(v);
  return j.dump();
}

std::string check_range(const ParamSpec& spec, double v) {
  if (!std::isfinite(v)) return "must be a finite number";
  if (spec.min && v < *spec.min) return "must be >= " + format_number(*spec.min);
  if (spec.max && v > *spec.max) return "must be <= " + format_number(*spec.max);
  return {};
}

std::string describe_json_type(const nlohmann::json& v) {
  if (v.is_number_integer()) return "an integer";
  if (v.is_number_float()) return "a number";
  if (v.is_boolean()) return "a boolean";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

// Empty when `element` fits a scalar kind.
std::string check_scalar(const ParamSpec& spec, ParamKind kind, const nlohmann::json& element) {
  const std::string got = " (got " + describe_json_type(element) + " " + element.dump() + ")";
  switch (kind) {
    case ParamKind::Bool:
      return element.is_boolean() ? std::string{} : "expected a boolean" + got;
    case ParamKind::Int:
      if (!element.is_number_integer()) return "expected an integer" + got;
      return check_range(spec, element.get<double>());
    case ParamKind::Float:
      if (!element.is_number()) return "expected a number" + got;
      return check_range(spec, element.get<double>());
    case ParamKind::String:
      return element.is_string() ? std::string{} : "expected a string" + got;
    case ParamKind::Enum: {
      if (!element.is_string()) return "expected a string" + got;
      const auto& s = element.get_ref<const std::string&>();
      for (const auto& c : spec.choices)
        if (c == s) return {};
      std::string list;
      for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
      return "'" + s + "' is not one of: " + list;
    }
    default:
      return "internal: not a scalar kind";
  }
}

ParamKind element_kind(ParamKind kind) {
  switch (kind) {
    case ParamKind::IntArray: return ParamKind::Int;
    case ParamKind::FloatArray: return ParamKind::Float;
    case ParamKind::StringArray: return ParamKind::String;
    default: return kind;
  }
}

bool is_array_kind(ParamKind kind) {
  return kind == ParamKind::IntArray || kind == ParamKind::FloatArray || kind == ParamKind::StringArray;
}

}  // namespace

std::string check_param_value(const ParamSpec& spec, const nlohmann::json& value) {
  if (!is_array_kind(spec.kind)) return check_scalar(spec, spec.kind, value);
  if (!value.is_array()) return std::string("expected an array of ") + to_string(element_kind(spec.kind)) +
                                " (got " + describe_json_type(value) + ")";
  for (std::size_t i = 0; i < value.size(); ++i) {
    std::string problem = check_scalar(spec, element_kind(spec.kind), value[i]);
    if (!problem.empty()) return "element " + std::to_string(i) + ": " + problem;
  }
  return {};
}

const nlohmann::json& Params::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("parameter '" + name + "' was not declared by the node");
  if (read_log_ != nullptr) read_log_->names.insert(name);
  return *it;
}

bool Params::get_bool(const std::string& name) const { return at(name).get<bool>(); }
std::int64_t Params::get_int(const std::string& name) const { return at(name).get<std::int64_t>(); }
double Params::get_float(const std::string& name) const { return at(name).get<double>(); }
std::string Params::get_string(const std::string& name) const { return at(name).get<std::string>(); }
std::vector<std::int64_t> Params::get_int_array(const std::string& name) const {
  return at(name).get<std::vector<std::int64_t>>();
}
std::vector<double> Params::get_float_array(const std::string& name) const {
  return at(name).get<std::vector<double>>();
}
std::vector<std::string> Params::get_string_array(const std::string& name) const {
  return at(name).get<std::vector<std::string>>();
}

}  // namespace utx::graph
