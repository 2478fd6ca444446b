#pragma once
// All node implementations known to this run: built-ins registered by an explicit call, plus
// whatever plugins added.

#include <string>
#include <vector>

#include "graph/node.h"

namespace utx::graph {

class Registry {
 public:
  // Throws std::invalid_argument on a duplicate (type, impl) or an incomplete descriptor.
  void add(NodeDescriptor descriptor);

  // Null when unknown. An empty impl selects the type's default implementation.
  const NodeDescriptor* find(const std::string& type, const std::string& impl = {}) const;
  std::vector<std::string> types() const;                              // sorted
  std::vector<const NodeDescriptor*> impls(const std::string& type) const;  // default first
  const std::vector<NodeDescriptor>& all() const { return descriptors_; }

 private:
  std::vector<NodeDescriptor> descriptors_;
};

}  // namespace utx::graph
