#include "nodes/graph_cut_select/alpha_expansion.h"

#include <algorithm>
#include <utility>

#include "nodes/graph_cut_select/max_flow.h"

namespace utx::nodes {

ExpansionResult alpha_expansion(const SelectionProblem& problem, std::vector<std::int32_t> initial,
                                const ExpansionOptions& options, const graph::Interrupter& interrupter) {
  const std::size_t num_faces = problem.num_faces();
  // Faces that may take each view, with the slot of that view in the face's label list.
  std::vector<std::int32_t> views(problem.labels.begin(), problem.labels.end());
  std::sort(views.begin(), views.end());
  views.erase(std::unique(views.begin(), views.end()), views.end());
  std::vector<std::size_t> view_offsets(views.size() + 1, 0);
  auto view_rank = [&](std::int32_t v) { return static_cast<std::size_t>(std::lower_bound(views.begin(), views.end(), v) - views.begin()); };
  std::vector<std::uint32_t> label_rank(problem.labels.size());
  for (std::size_t k = 0; k < problem.labels.size(); ++k) {
    label_rank[k] = static_cast<std::uint32_t>(view_rank(problem.labels[k]));
    ++view_offsets[label_rank[k] + 1];
  }
  for (std::size_t r = 0; r < views.size(); ++r) view_offsets[r + 1] += view_offsets[r];
  // Members of each view with their data cost for it, in the order the expansions read them: the
  // costs looked up through the label lists missed the cache on most reads.
  std::vector<std::uint32_t> member_face(problem.labels.size());
  std::vector<Cost> member_cost(problem.labels.size());
  {
    std::vector<std::size_t> cursor(view_offsets.begin(), view_offsets.end() - 1);
    for (std::size_t f = 0; f < num_faces; ++f)
      for (std::size_t k = problem.label_offsets[f]; k < problem.label_offsets[f + 1]; ++k) {
        const std::size_t at = cursor[label_rank[k]]++;
        member_face[at] = static_cast<std::uint32_t>(f);
        member_cost[at] = problem.data_cost[k];
      }
  }

  ExpansionResult result;
  result.face_view = std::move(initial);
  auto& face_view = result.face_view;
  result.energy = energy(problem, face_view);
  // Data cost of each face's current view.
  std::vector<Cost> current_cost(num_faces, 0);
  for (std::size_t f = 0; f < num_faces; ++f)
    if (face_view[f] != kNoView) current_cost[f] = problem.cost_of(f, face_view[f]);
  const Cost w = problem.potts;
  std::vector<std::int32_t> active_index(num_faces, -1);
  std::vector<std::uint32_t> active_faces;
  std::vector<Cost> keep_cost, alpha_cost, unary0, unary1;
  std::vector<std::int32_t> proposed;
  MaxFlow flow;
  // An expansion is a pure function of the labels of its view's members and their neighbours.
  // `dirty[r]` is cleared once expansion r left the labeling unchanged (or applied its best move,
  // after which repeating it cannot lower the energy) and set again when a face it depends on changes
  // its view, so skipping clean expansions gives exactly the result of running them.
  std::vector<std::uint8_t> dirty(views.size(), 1);
  auto mark_dependents = [&](std::uint32_t g) {
    for (std::size_t k = problem.label_offsets[g]; k < problem.label_offsets[g + 1]; ++k) dirty[label_rank[k]] = 1;
    for (const std::uint32_t h : problem.adjacency.of(g))
      for (std::size_t k = problem.label_offsets[h]; k < problem.label_offsets[h + 1]; ++k) dirty[label_rank[k]] = 1;
  };

  for (int cycle = 0; cycle < options.max_cycles; ++cycle) {
    const Cost energy_before_cycle = result.energy;
    for (std::size_t r = 0; r < views.size(); ++r) {
      if (!dirty[r]) continue;
      interrupter.check_cancelled();
      const std::int32_t alpha = views[r];
      active_faces.clear();
      keep_cost.clear();
      alpha_cost.clear();
      for (std::size_t m = view_offsets[r]; m < view_offsets[r + 1]; ++m) {
        const std::uint32_t f = member_face[m];
        if (face_view[f] == alpha) continue;
        active_index[f] = static_cast<std::int32_t>(active_faces.size());
        active_faces.push_back(f);
        keep_cost.push_back(current_cost[f]);
        alpha_cost.push_back(member_cost[m]);
      }
      dirty[r] = 0;
      if (active_faces.empty()) continue;
      unary0.assign(keep_cost.begin(), keep_cost.end());
      unary1.assign(alpha_cost.begin(), alpha_cost.end());

      // Energy of the terms this move can change, for the current labeling; the cut's value
      // gives the best the move can reach (plus the same constant).
      flow.reset(active_faces.size());
      Cost current = 0;
      for (std::size_t i = 0; i < active_faces.size(); ++i) {
        const std::uint32_t f = active_faces[i];
        const std::int32_t lf = face_view[f];
        current += unary0[i];
        for (const std::uint32_t g : problem.adjacency.of(f)) {
          const std::int32_t lg = face_view[g];
          if (lg == kNoView) continue;
          const std::int32_t j = active_index[g];
          if (j >= 0) {
            if (f > g) continue;  // each active pair once
            const Cost a = lf != lg ? w : 0;  // E(0,0); E(0,1) = E(1,0) = w; E(1,1) = 0
            current += a;
            unary1[i] += w - a;
            unary1[static_cast<std::size_t>(j)] -= w;
            if (2 * w - a > 0) flow.add_edge(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), 2 * w - a);
          } else {
            const Cost keep = lf != lg ? w : 0;
            current += keep;
            unary0[i] += keep;
            unary1[i] += alpha != lg ? w : 0;
          }
        }
      }
      for (std::size_t i = 0; i < active_faces.size(); ++i) flow.set_terminal(i, unary0[i], unary1[i]);
      flow.solve();

      // Exact energy of the move's result over the same terms.
      proposed.resize(active_faces.size());
      for (std::size_t i = 0; i < active_faces.size(); ++i)
        proposed[i] = flow.in_source_set(i) ? face_view[active_faces[i]] : alpha;
      auto label_after = [&](std::uint32_t g) {
        const std::int32_t j = active_index[g];
        return j >= 0 ? proposed[static_cast<std::size_t>(j)] : face_view[g];
      };
      Cost after = 0;
      for (std::size_t i = 0; i < active_faces.size(); ++i) {
        const std::uint32_t f = active_faces[i];
        after += proposed[i] == alpha ? alpha_cost[i] : keep_cost[i];
        for (const std::uint32_t g : problem.adjacency.of(f)) {
          if (face_view[g] == kNoView || (active_index[g] >= 0 && f > g)) continue;
          if (proposed[i] != label_after(g)) after += w;
        }
      }
      for (const std::uint32_t f : active_faces) active_index[f] = -1;
      if (after < current) {
        for (std::size_t i = 0; i < active_faces.size(); ++i) {
          const std::uint32_t f = active_faces[i];
          if (face_view[f] == proposed[i]) continue;
          face_view[f] = proposed[i];
          current_cost[f] = alpha_cost[i];
          mark_dependents(f);
        }
        dirty[r] = 0;
        result.energy -= current - after;
        ++result.moves_accepted;
      }
    }
    result.cycles = cycle + 1;
    const Cost gain = energy_before_cycle - result.energy;
    if (static_cast<double>(gain) <= options.min_cycle_gain * static_cast<double>(energy_before_cycle)) break;
  }
  return result;
}

}  // namespace utx::nodes
