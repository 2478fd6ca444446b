#pragma once
// Alpha-expansion (Boykov, Veksler, Zabih) on the view-selection MRF: for each view alpha in turn,
// the faces that may take alpha choose between keeping their view and switching to alpha; the
// best such move is a minimum s-t cut (Boykov-Kolmogorov max-flow, max_flow.h). Cycles over all
// views repeat until one lowers the energy by no more than a given fraction.

#include <cstdint>
#include <vector>

#include "graph/interrupter.h"
#include "nodes/graph_cut_select/selection_problem.h"

namespace utx::nodes {

struct ExpansionOptions {
  int max_cycles = 10;
  // A cycle that lowers the energy by this fraction of it or less is the last one: late cycles
  // gain little but cost nearly as much as the first, since almost every view has a face whose
  // neighbourhood changed (docs/selection.md). 0 runs until a cycle gives no decrease.
  double min_cycle_gain = 1e-3;
};

struct ExpansionResult {
  std::vector<std::int32_t> face_view;
  Cost energy = 0;
  int cycles = 0;
  std::size_t moves_accepted = 0;  // expansions that lowered the energy
};

// `initial` must be a valid labeling of `problem` (e.g. best_view_labeling). `interrupter` is asked
// before each expansion and may throw graph::Cancelled; it reports no progress.
ExpansionResult alpha_expansion(const SelectionProblem& problem, std::vector<std::int32_t> initial,
                                const ExpansionOptions& options, const graph::Interrupter& interrupter);

}  // namespace utx::nodes
