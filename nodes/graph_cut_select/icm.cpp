#include "nodes/graph_cut_select/icm.h"

namespace utx::nodes {

IcmResult iterated_conditional_modes(const SelectionProblem& problem, std::vector<std::int32_t> initial, int max_sweeps) {
  IcmResult result;
  result.face_view = std::move(initial);
  auto& face_view = result.face_view;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    bool changed = false;
    for (std::size_t f = 0; f < problem.num_faces(); ++f) {
      if (face_view[f] == kNoView) continue;
      const auto neighbours = problem.adjacency.of(f);
      auto local_cost = [&](std::size_t k) {
        Cost c = problem.data_cost[k];
        for (const std::uint32_t g : neighbours)
          if (face_view[g] != kNoView && face_view[g] != problem.labels[k]) c += problem.potts;
        return c;
      };
      std::size_t best_k = 0;
      Cost best = -1;
      for (std::size_t k = problem.label_offsets[f]; k < problem.label_offsets[f + 1]; ++k) {
        const Cost c = local_cost(k);
        // Strictly better only, or the current view when tied: ICM must never raise the energy.
        if (best < 0 || c < best || (c == best && problem.labels[k] == face_view[f])) {
          best = c;
          best_k = k;
        }
      }
      if (problem.labels[best_k] != face_view[f]) {
        face_view[f] = problem.labels[best_k];
        changed = true;
      }
    }
    result.sweeps = sweep + 1;
    if (!changed) break;
  }
  result.energy = energy(problem, face_view);
  return result;
}

}  // namespace utx::nodes
