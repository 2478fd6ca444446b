#include "graph/node_checks.h"

namespace utx::graph {

namespace {

std::string join_names(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& i : items) text += (text.empty() ? "" : ", ") + i;
  return text;
}

}  // namespace

Params resolve_params(const NodeDescriptor& d, const std::map<std::string, GivenParam>& given,
                      SuggestionBudget& suggestions, Diagnostics& diagnostics) {
  std::vector<std::string> declared;
  for (const auto& p : d.params) declared.push_back(p.name);
  nlohmann::json values = nlohmann::json::object();
  for (const auto& p : d.params) values[p.name] = p.default_value;
  for (const auto& [key, entry] : given) {
    const ParamSpec* spec = nullptr;
    for (const auto& p : d.params)
      if (p.name == key) spec = &p;
    if (spec == nullptr) {
      diagnostics.error(DiagnosticKind::UnknownParameter, entry.location,
                        "unknown parameter '" + key + "' of " + d.type + "/" + d.impl +
                            suggestions.did_you_mean(key, declared) +
                            (declared.empty() ? "; it has no parameters" : "; parameters: " + join_names(declared)));
      continue;
    }
    const std::string problem = check_param_value(*spec, entry.value);
    if (!problem.empty()) {
      diagnostics.error(DiagnosticKind::InvalidParameter, entry.location,
                        "parameter '" + key + "' (" + to_string(spec->kind) + "): " + problem);
      continue;
    }
    values[key] = entry.value;
  }
  return Params(std::move(values));
}

const PortSpec* find_input_port(const NodeDescriptor& d, const std::string& port, const std::string& location,
                                SuggestionBudget& suggestions, Diagnostics& diagnostics) {
  std::vector<std::string> declared;
  for (const auto& p : d.inputs) {
    if (p.name == port) return &p;
    declared.push_back(p.name);
  }
  diagnostics.error(DiagnosticKind::UnknownPort, location,
                    "unknown input port '" + port + "' of " + d.type + "/" + d.impl +
                        suggestions.did_you_mean(port, declared) + "; inputs: " + join_names(declared));
  return nullptr;
}

void check_required_inputs(const NodeDescriptor& d, const std::set<std::string>& connected, const std::string& location,
                           Diagnostics& diagnostics) {
  for (const auto& p : d.inputs)
    if (!p.optional && !connected.contains(p.name))
      diagnostics.error(DiagnosticKind::UnconnectedInput, location,
                        "required input '" + p.name + "' (" + p.type + ") is not connected");
}

void check_outputs(const NodeDescriptor& d, const std::map<std::string, Packet>& outputs, Diagnostics& diagnostics) {
  for (const auto& port : d.outputs) {
    auto it = outputs.find(port.name);
    if (it == outputs.end() || it->second.empty())
      diagnostics.error(DiagnosticKind::MissingOutput, "output " + port.name,
                        "did not set its output '" + port.name + "'");
    else if (it->second.type_name() != port.type)
      diagnostics.error(DiagnosticKind::MissingOutput, "output " + port.name,
                        "set output '" + port.name + "' to a " + it->second.type_name() + ", declared " + port.type);
  }
}

}  // namespace utx::graph
