#pragma once
// Human-readable descriptions of registered nodes, all from their descriptors: the text of
// `utexgen inspect` and the Markdown pages of docs/nodes/.

#include <string>

#include "graph/registry.h"

namespace utx::graph {

// Range or choices of a parameter: "[0, 90]", ">= 1", "one of: a, b", or empty.
std::string describe_constraint(const ParamSpec& spec);

// Ports, parameters (kind, default, range, doc), scope, concurrency and version of one impl.
std::string describe_node_text(const NodeDescriptor& descriptor);

// The type's contract once (doc, scope, ports, shared parameters), then every implementation
// (default first) with only what it adds: its doc, the optional inputs it requires, its own
// parameters. `utexgen inspect TYPE`.
std::string describe_type_text(const Registry& registry, const std::string& type);

// The same as one Markdown page (docs/nodes/TYPE.md).
std::string describe_type_markdown(const Registry& registry, const std::string& type);

}  // namespace utx::graph
