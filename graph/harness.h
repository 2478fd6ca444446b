#pragma once
// NodeHarness runs one node on hand-made inputs, without a pipeline file: the way every node is
// unit-tested.
//
//   NodeHarness h(registry, "CoarseVisibility");          // default impl
//   h.param("angle_limit_deg", 80.0).input("tile", tile).input("depth", depth);
//   h.run();
//   const auto& cands = h.output<Candidates>("candidates");

#include <map>
#include <string>

#include "graph/node.h"
#include "graph/registry.h"

namespace utx::graph {

class NodeHarness {
 public:
  NodeHarness(const Registry& registry, const std::string& type, const std::string& impl = {});

  NodeHarness& param(const std::string& name, nlohmann::json value);
  NodeHarness& input(const std::string& port, Packet packet);
  template <class T>
  NodeHarness& input(const std::string& port, T value) {
    return input(port, Packet::make<T>(std::move(value)));
  }
  // Like input(), but the harness keeps no reference: the node may take the value itself, as it
  // does from a producer no other node reads in a pipeline. For one run().
  NodeHarness& hand_over(const std::string& port, Packet packet);
  NodeHarness& tile(std::string tile_id);

  // Validates parameters and inputs against the descriptor (throws std::invalid_argument listing
  // every problem), runs process(), and checks that every declared output was set.
  NodeHarness& run();

  const Packet& output_packet(const std::string& port) const;
  // Moves an output out of the harness (e.g. to hand it over to the next node's harness).
  Packet release_output(const std::string& port);
  template <class T>
  const T& output(const std::string& port) const {
    return output_packet(port).get<T>();
  }
  const std::map<std::string, double>& stats() const { return stats_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  const NodeDescriptor& descriptor() const { return *descriptor_; }

 private:
  const NodeDescriptor* descriptor_;
  nlohmann::json params_ = nlohmann::json::object();
  std::map<std::string, Packet> inputs_;
  std::map<std::string, Packet> handed_over_;
  std::map<std::string, Packet> outputs_;
  std::map<std::string, double> stats_;
  std::vector<std::string> warnings_;
  std::string tile_id_ = "test";
};

}  // namespace utx::graph
