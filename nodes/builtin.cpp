#include "nodes/builtin.h"

// --- node registration headers (one line each) ---
// --- end node registration headers ---

namespace utx::nodes {

void register_builtin_nodes(graph::Registry& registry) {
  // --- node registration calls (one line each) ---
  // --- end node registration calls ---
  (void)registry;
}

}  // namespace utx::nodes
