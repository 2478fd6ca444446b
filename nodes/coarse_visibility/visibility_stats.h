#pragma once
// Counters every CoarseVisibility impl reports into run.json.

#include <chrono>
#include <cstddef>

#include "graph/node.h"
#include "nodes/common/candidates.h"

namespace utx::nodes {

inline void report_visibility_stats(graph::NodeContext& ctx, std::size_t geometric_pairs, const Candidates& cands,
                                    std::chrono::steady_clock::time_point start) {
  std::size_t undecided = 0;
  for (const Candidate& c : cands.entries) undecided += c.status == PairStatus::Undecided;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ctx.stat("faces", static_cast<double>(cands.num_faces()));
  ctx.stat("geometric_pairs", static_cast<double>(geometric_pairs));
  ctx.stat("candidate_pairs", static_cast<double>(cands.entries.size()));
  ctx.stat("undecided_pairs", static_cast<double>(undecided));
  ctx.stat("vertex_pairs", static_cast<double>(cands.vertex_views.size()));
  ctx.stat("seconds", seconds);
  ctx.stat("pairs_per_second", seconds > 0 ? geometric_pairs / seconds : 0.0);
}

}  // namespace utx::nodes
