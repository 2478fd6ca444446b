#include "graph/harness.h"

#include "graph/diagnostics.h"
#include "graph/edit_distance.h"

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
  Diagnostics problems;
  nlohmann::json values = nlohmann::json::object();
  std::vector<std::string> declared;
  for (const auto& p : d.params) {
    values[p.name] = p.default_value;
    declared.push_back(p.name);
  }
  for (const auto& [name, value] : params_.items()) {
    const ParamSpec* spec = nullptr;
    for (const auto& p : d.params)
      if (p.name == name) spec = &p;
    if (spec == nullptr) {
      problems.error("param " + name, "unknown parameter" + did_you_mean(name, declared));
      continue;
    }
    const std::string bad = check_param_value(*spec, value);
    if (!bad.empty()) problems.error("param " + name, bad);
    else values[name] = value;
  }
  for (const auto& [port, packet] : inputs) {
    const PortSpec* spec = nullptr;
    for (const auto& p : d.inputs)
      if (p.name == port) spec = &p;
    if (spec == nullptr) problems.error("input " + port, "unknown input port");
    else if (packet.empty()) problems.error("input " + port, "empty packet");
    else if (packet.type_name() != spec->type)
      problems.error("input " + port, "expects " + spec->type + ", got " + packet.type_name());
  }
  for (const auto& p : d.inputs)
    if (!p.optional && !inputs.contains(p.name)) problems.error("input " + p.name, "required input not given");
  if (!problems.empty()) throw ValidationError("NodeHarness " + d.type + "/" + d.impl, problems);

  const Params params(std::move(values));
  const std::unique_ptr<Node> node = d.create(params);
  NodeContext ctx(d.type, d.scope == Scope::Global ? std::string{} : tile_id_, &params, std::move(inputs));
  node->process(ctx);

  Diagnostics missing;
  for (const auto& p : d.outputs) {
    auto it = ctx.outputs().find(p.name);
    if (it == ctx.outputs().end() || it->second.empty()) missing.error("output " + p.name, "not set by process()");
    else if (it->second.type_name() != p.type)
      missing.error("output " + p.name, "declared " + p.type + ", set " + it->second.type_name());
  }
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
