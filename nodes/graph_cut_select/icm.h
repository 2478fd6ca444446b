#pragma once
// Iterated conditional modes: every face in turn takes the view that minimises its own data cost
// plus its Potts terms with the current neighbours; sweeps repeat until nothing changes. A greedy
// baseline for alpha-expansion's energies.

#include <cstdint>
#include <vector>

#include "nodes/graph_cut_select/selection_problem.h"

namespace utx::nodes {

struct IcmResult {
  std::vector<std::int32_t> face_view;
  Cost energy = 0;
  int sweeps = 0;
};

IcmResult iterated_conditional_modes(const SelectionProblem& problem, std::vector<std::int32_t> initial, int max_sweeps);

}  // namespace utx::nodes
