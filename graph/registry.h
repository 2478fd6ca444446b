#pragma once
// All node types and implementations known to this run: built-ins registered by an explicit call,
// plus whatever plugins added. A type's contract (ports, scope, shared parameters) is registered
// once; every implementation must fit it.

#include <string>
#include <vector>

#include "graph/node.h"

namespace utx::graph {

class Registry {
 public:
  // Throws std::invalid_argument on a duplicate or incomplete type, or one whose implementations
  // were registered before it.
  void add_type(NodeType type);

  // An implementation of a type registered with add_type. Throws std::invalid_argument on an
  // unknown type, a duplicate (type, impl), a required input that is not an optional input of the
  // type, a parameter the type already shares, or an incomplete implementation.
  void add_impl(NodeImpl impl);

  // A whole descriptor. For a type not registered yet, its scope and ports become the type's
  // contract (with no shared parameters). For a registered type they must be the type's (an input
  // optional in the type may be required here), and its params are its own: the registry rejects
  // it otherwise, naming every port that differs. Built on add_type and add_impl: the descriptor
  // becomes the type's contract (when new) and an implementation of it, checked as every other.
  void add(NodeDescriptor descriptor);

  // Null when unknown. An empty impl selects the type's default implementation.
  const NodeDescriptor* find(const std::string& type, const std::string& impl = {}) const;
  const NodeType* type(const std::string& name) const;  // null when unknown
  std::vector<std::string> types() const;                                   // sorted
  std::vector<const NodeDescriptor*> impls(const std::string& type) const;  // default first
  const std::vector<NodeDescriptor>& all() const { return descriptors_; }

  // The parameters the implementation adds to its type's shared ones.
  std::vector<const ParamSpec*> own_params(const NodeDescriptor& descriptor) const;
  // The type's optional inputs that the implementation requires.
  std::vector<const PortSpec*> required_optional_inputs(const NodeDescriptor& descriptor) const;

 private:
  void add_merged(NodeDescriptor descriptor);

  std::vector<NodeType> types_;
  std::vector<NodeDescriptor> descriptors_;
};

}  // namespace utx::graph
