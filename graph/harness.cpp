#include "graph/harness.h"

#include "graph/cache_key.h"
#include "graph/diagnostics.h"
#include "graph/node_checks.h"

namespace utx::graph {

NodeHarness::NodeHarness(const Registry& registry, const std::string& type, const std::string& impl)
    : descriptor_(registry.find(type, impl)) {
  if (descriptor_ == nullptr) {
    std::string known;
    for (const auto* d : registry.impls(type)) known += (known.empty() ? "" : ", ") + d->impl;
    throw std::invalid_argument("NodeHarness: no node " + type + (impl.empty() ? " (default impl)" : "/" + impl) +
                                (known.empty() ? "; the type is not registered" : "; registered impls: " + known));
  }
}

NodeHarness& NodeHarness::param(const std::string& name, nlohmann::json value) {
  params_[name] = std::move(value);
  return *this;
}

NodeHarness& NodeHarness::input(const std::string& port, Packet packet) {
  handed_over_.erase(port);
  inputs_[port] = std::move(packet);
  return *this;
}

NodeHarness& NodeHarness::hand_over(const std::string& port, Packet packet) {
  inputs_.erase(port);
  handed_over_[port] = std::move(packet);
  return *this;
}

NodeHarness& NodeHarness::tile(std::string tile_id) {
  tile_id_ = std::move(tile_id);
  return *this;
}

NodeHarness& NodeHarness::run() {
  const NodeDescriptor& d = *descriptor_;
  std::map<std::string, Packet> inputs = inputs_;
  for (auto& [port, packet] : handed_over_) inputs[port] = std::move(packet);
  handed_over_.clear();
  // The validator's checks, with "param NAME" and "input NAME" for locations.
  Diagnostics problems;
  SuggestionBudget suggestions;
  std::map<std::string, GivenParam> given;
  for (const auto& [name, value] : params_.items()) given[name] = {value, "param " + name};
  const Params params = resolve_params(d, given, suggestions, problems);
  std::set<std::string> connected;
  for (const auto& [port, packet] : inputs) {
    const std::string at = "input " + port;
    const PortSpec* spec = find_input_port(d, port, at, suggestions, problems);
    if (spec == nullptr) continue;
    connected.insert(port);
    if (packet.empty()) {
      problems.error(DiagnosticKind::UnconnectedInput, at, "input '" + port + "' was given an empty packet");
      continue;
    }
    if (packet.type_name() != spec->type)
      problems.error(DiagnosticKind::PortTypeMismatch, at,
                     "input '" + port + "' expects " + spec->type + ", got " + packet.type_name());
  }
  check_required_inputs(d, connected, "inputs", problems);
  if (!problems.empty()) throw ValidationError("NodeHarness " + d.type + "/" + d.impl, problems);

  const std::unique_ptr<Node> node = d.create(params);
  // The key a pipeline would give this node with its inputs from sources named after their ports.
  std::vector<KeyedInput> keyed;
  for (const auto& [port, packet] : inputs) keyed.push_back({port, true, port, 0, {}});
  NodeContext ctx(d.type, d.scope == Scope::Global ? std::string{} : tile_id_, &params, std::move(inputs));
  ctx.set_cache_key(node_cache_key(d, params, keyed));
  node->process(ctx);

  Diagnostics missing;
  check_outputs(d, ctx.outputs(), missing);
  if (!missing.empty()) throw std::logic_error(missing.format("NodeHarness " + d.type + "/" + d.impl));
  outputs_ = std::move(ctx.outputs());
  stats_ = ctx.stats();
  warnings_ = ctx.warnings();
  return *this;
}

const Packet& NodeHarness::output_packet(const std::string& port) const {
  auto it = outputs_.find(port);
  if (it == outputs_.end())
    throw std::out_of_range("NodeHarness " + descriptor_->type + ": no output '" + port + "' (did run() succeed?)");
  return it->second;
}

Packet NodeHarness::release_output(const std::string& port) {
  output_packet(port);  // throws naming the port when there is none
  Packet packet = std::move(outputs_.at(port));
  outputs_.erase(port);
  return packet;
}

}  // namespace utx::graph
