#include "graph/cache_key.h"

#include "core/hash.h"

namespace utx::graph {

std::uint64_t node_cache_key(const NodeDescriptor& d, const Params& params, const std::vector<KeyedInput>& inputs) {
  core::Fnv1a64 h;
  h.field("utexgen-node-key-1").field(d.type).field(d.impl).field(std::to_string(d.version));
  // nlohmann's object is ordered by key, so dump() is canonical; numbers keep their JSON form.
  for (const auto& spec : d.params)
    if (spec.affects_result) h.field(spec.name).field(params.json().at(spec.name).dump());
  for (const KeyedInput& input : inputs) {
    h.field(input.port);
    if (input.from_source) h.field("source").field(input.source);
    else h.field(core::to_hex(input.key)).field(input.output_port);
  }
  return h.value();
}

std::map<std::string, std::uint64_t> node_cache_keys(const Pipeline& pipeline) {
  std::map<std::string, std::uint64_t> keys;
  for (const auto& node : pipeline.nodes) {  // dependency order: upstream keys exist already
    std::vector<KeyedInput> inputs;
    for (const auto& [port, c] : node.inputs) {
      if (c.from_source) inputs.push_back({port, true, c.node, 0, {}});
      else inputs.push_back({port, false, {}, keys.at(c.node), c.port});
    }
    keys[node.name] = node_cache_key(*node.descriptor, node.params, inputs);
  }
  return keys;
}

std::uint64_t pipeline_fingerprint(const Pipeline& pipeline) {
  core::Fnv1a64 h;
  for (const auto& [name, key] : node_cache_keys(pipeline)) {
    const PipelineNode* node = pipeline.find(name);
    if (node != nullptr && node->scope() == Scope::AfterTiles) continue;
    h.field(name).field(core::to_hex(key));
  }
  return h.value();
}

}  // namespace utx::graph
