#include "nodes/graph_cut_select/alpha_expansion.h"

#include <algorithm>
#include <utility>

#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/property_map/property_map.hpp>
#include <boost/range/iterator_range.hpp>

namespace utx::nodes {
namespace {

struct FlowEdge {
  Cost capacity = 0;
  Cost residual = 0;
  std::size_t id = 0;  // position in the edge list; an edge and its reverse are ids 2k and 2k+1
};
using FlowGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, FlowEdge>;
using FlowVertex = boost::graph_traits<FlowGraph>::vertex_descriptor;
using FlowEdgeDesc = boost::graph_traits<FlowGraph>::edge_descriptor;

// Binary choice of one expansion for active face i: x = 0 keeps its view, x = 1 takes alpha.
// Energy = sum_i unary_i(x_i) + sum over edges K * (1 - x_from) * x_to + constant.
struct ExpansionMove {
  std::vector<Cost> unary0, unary1;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  // (from, to) active indices
  std::vector<Cost> edge_capacity;
};

// Solves the move by a minimum cut; returns x per active face.
std::vector<std::uint8_t> solve_move(const ExpansionMove& move) {
  const std::size_t n = move.unary0.size();
  const FlowVertex source = n, sink = n + 1;
  std::vector<std::pair<FlowVertex, FlowVertex>> arcs;
  std::vector<FlowEdge> props;
  auto add_arc_pair = [&](FlowVertex a, FlowVertex b, Cost capacity) {
    props.push_back({capacity, capacity, arcs.size()});
    arcs.emplace_back(a, b);
    props.push_back({0, 0, arcs.size()});
    arcs.emplace_back(b, a);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Cost base = std::min(move.unary0[i], move.unary1[i]);
    // Source side means x = 0: cutting i -> sink pays unary0, cutting source -> i pays unary1.
    if (move.unary1[i] > base) add_arc_pair(source, i, move.unary1[i] - base);
    if (move.unary0[i] > base) add_arc_pair(i, sink, move.unary0[i] - base);
  }
  for (std::size_t k = 0; k < move.edges.size(); ++k)
    if (move.edge_capacity[k] > 0) add_arc_pair(move.edges[k].first, move.edges[k].second, move.edge_capacity[k]);

  FlowGraph g(boost::edges_are_unsorted_multi_pass, arcs.begin(), arcs.end(), props.begin(), n + 2);
  const auto edge_index = boost::get(boost::edge_index, g);
  std::vector<FlowEdgeDesc> by_id(arcs.size());
  for (const FlowEdgeDesc e : boost::make_iterator_range(boost::edges(g))) by_id[g[e].id] = e;
  std::vector<FlowEdgeDesc> reverse(arcs.size());
  for (const FlowEdgeDesc e : boost::make_iterator_range(boost::edges(g))) reverse[boost::get(boost::edge_index, g, e)] = by_id[g[e].id ^ 1];

  std::vector<FlowEdgeDesc> predecessor(n + 2);
  std::vector<boost::default_color_type> color(n + 2);
  std::vector<long> distance(n + 2);
  const auto vertex_index = boost::get(boost::vertex_index, g);
  boost::boykov_kolmogorov_max_flow(g, boost::get(&FlowEdge::capacity, g), boost::get(&FlowEdge::residual, g),
                                    boost::make_iterator_property_map(reverse.begin(), edge_index),
                                    boost::make_iterator_property_map(predecessor.begin(), vertex_index),
                                    boost::make_iterator_property_map(color.begin(), vertex_index),
                                    boost::make_iterator_property_map(distance.begin(), vertex_index), vertex_index,
                                    source, sink);
  // The source tree (black) is exactly the set reachable from the source in the residual graph.
  std::vector<std::uint8_t> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = color[i] == boost::black_color ? 0 : 1;
  return x;
}

}  // namespace

ExpansionResult alpha_expansion(const SelectionProblem& problem, std::vector<std::int32_t> initial, int max_cycles,
                                const std::function<void()>& check_cancelled) {
  const std::size_t num_faces = problem.num_faces();
  // Faces that may take each view, with the slot of that view in the face's label list.
  std::vector<std::int32_t> views(problem.labels.begin(), problem.labels.end());
  std::sort(views.begin(), views.end());
  views.erase(std::unique(views.begin(), views.end()), views.end());
  std::vector<std::size_t> view_offsets(views.size() + 1, 0);
  auto view_rank = [&](std::int32_t v) { return static_cast<std::size_t>(std::lower_bound(views.begin(), views.end(), v) - views.begin()); };
  for (const std::int32_t v : problem.labels) ++view_offsets[view_rank(v) + 1];
  for (std::size_t r = 0; r < views.size(); ++r) view_offsets[r + 1] += view_offsets[r];
  std::vector<std::uint32_t> member_face(problem.labels.size()), member_slot(problem.labels.size());
  {
    std::vector<std::size_t> cursor(view_offsets.begin(), view_offsets.end() - 1);
    for (std::size_t f = 0; f < num_faces; ++f)
      for (std::size_t k = problem.label_offsets[f]; k < problem.label_offsets[f + 1]; ++k) {
        const std::size_t at = cursor[view_rank(problem.labels[k])]++;
        member_face[at] = static_cast<std::uint32_t>(f);
        member_slot[at] = static_cast<std::uint32_t>(k);
      }
  }

  ExpansionResult result;
  result.face_view = std::move(initial);
  auto& face_view = result.face_view;
  result.energy = energy(problem, face_view);
  const Cost w = problem.potts;
  std::vector<std::int32_t> active_index(num_faces, -1);
  ExpansionMove move;
  std::vector<std::uint32_t> active_faces;

  for (int cycle = 0; cycle < max_cycles; ++cycle) {
    const Cost energy_before_cycle = result.energy;
    for (std::size_t r = 0; r < views.size(); ++r) {
      if (check_cancelled) check_cancelled();
      const std::int32_t alpha = views[r];
      active_faces.clear();
      move.unary0.clear();
      move.unary1.clear();
      move.edges.clear();
      move.edge_capacity.clear();
      for (std::size_t m = view_offsets[r]; m < view_offsets[r + 1]; ++m) {
        const std::uint32_t f = member_face[m];
        if (face_view[f] == alpha) continue;
        active_index[f] = static_cast<std::int32_t>(active_faces.size());
        active_faces.push_back(f);
        move.unary0.push_back(problem.cost_of(f, face_view[f]));
        move.unary1.push_back(problem.data_cost[member_slot[m]]);
      }
      if (active_faces.empty()) continue;

      // Energy of the terms this move can change, for the current labeling; the cut's value
      // gives the best the move can reach (plus the same constant).
      Cost current = 0;
      for (std::size_t i = 0; i < active_faces.size(); ++i) {
        const std::uint32_t f = active_faces[i];
        const std::int32_t lf = face_view[f];
        current += move.unary0[i];
        for (const std::uint32_t g : problem.adjacency.of(f)) {
          const std::int32_t lg = face_view[g];
          if (lg == kNoView) continue;
          const std::int32_t j = active_index[g];
          if (j >= 0) {
            if (f > g) continue;  // each active pair once
            const Cost a = lf != lg ? w : 0;  // E(0,0); E(0,1) = E(1,0) = w; E(1,1) = 0
            current += a;
            move.unary1[i] += w - a;
            move.unary1[static_cast<std::size_t>(j)] -= w;
            move.edges.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
            move.edge_capacity.push_back(2 * w - a);
          } else {
            const Cost keep = lf != lg ? w : 0;
            current += keep;
            move.unary0[i] += keep;
            move.unary1[i] += alpha != lg ? w : 0;
          }
        }
      }
      const std::vector<std::uint8_t> x = solve_move(move);

      // Exact energy of the move's result over the same terms.
      std::vector<std::int32_t> proposed(active_faces.size());
      for (std::size_t i = 0; i < active_faces.size(); ++i) proposed[i] = x[i] ? alpha : face_view[active_faces[i]];
      auto label_after = [&](std::uint32_t g) {
        const std::int32_t j = active_index[g];
        return j >= 0 ? proposed[static_cast<std::size_t>(j)] : face_view[g];
      };
      Cost after = 0;
      for (std::size_t i = 0; i < active_faces.size(); ++i) {
        const std::uint32_t f = active_faces[i];
        after += problem.cost_of(f, proposed[i]);
        for (const std::uint32_t g : problem.adjacency.of(f)) {
          if (face_view[g] == kNoView || (active_index[g] >= 0 && f > g)) continue;
          if (proposed[i] != label_after(g)) after += w;
        }
      }
      if (after < current) {
        for (std::size_t i = 0; i < active_faces.size(); ++i) face_view[active_faces[i]] = proposed[i];
        result.energy -= current - after;
        ++result.moves_accepted;
      }
      for (const std::uint32_t f : active_faces) active_index[f] = -1;
    }
    result.cycles = cycle + 1;
    if (result.energy >= energy_before_cycle) break;
  }
  return result;
}

}  // namespace utx::nodes
