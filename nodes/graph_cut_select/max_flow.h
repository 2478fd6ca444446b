#pragma once
// Boykov-Kolmogorov max-flow / min-cut (search trees from both terminals, re-used across
// augmentations) for the binary moves of alpha-expansion, written for this project.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace utx::nodes {

// Boykov-Kolmogorov max-flow over arrays that stay allocated across expansions. Node i's terminal
// arcs are folded into one signed residual (> 0: residual from the source, < 0: residual to the
// sink). The arcs of an edge are stored side by side (arc a's reverse is a ^ 1) and each node's
// state is one record, so a step of the tree walks in augment and adopt, where the time goes,
// reads one arc pair and one node record.
class MaxFlow {
 public:
  // Each arc's residual stays below twice this, in 32 bits.
  static constexpr std::int64_t kMaxCapacity = std::int64_t{1} << 29;

  // Starts a new problem with n nodes; arcs are then given by add_edge.
  void reset(std::size_t n) {
    nodes_.assign(n, NodeState{});
    arcs_.clear();
  }
  // Source side means x = 0: cost_x1 is paid when the node ends on the sink side (x = 1).
  void set_terminal(std::size_t i, std::int64_t cost_x0, std::int64_t cost_x1) { nodes_[i].terminal = cost_x1 - cost_x0; }
  // Arc from -> to with capacity `capacity` (at most kMaxCapacity), reverse capacity 0.
  void add_edge(std::uint32_t from, std::uint32_t to, std::int64_t capacity) {
    if (capacity < 0 || capacity > kMaxCapacity)
      throw std::invalid_argument("max-flow arc capacity " + std::to_string(capacity) + " outside [0, 2^29]");
    arcs_.push_back({to, static_cast<std::int32_t>(capacity)});
    arcs_.push_back({from, 0});
  }

  // Runs the max-flow; afterwards in_source_set(i) tells whether i is reachable from the source in
  // the residual graph (the minimal source side of a minimum cut, the same for every max flow).
  void solve() {
    build_adjacency();
    push_along_short_paths();
    grow_augment_adopt();
    mark_source_reachable();
  }
  bool in_source_set(std::size_t i) const { return reachable_[i] != 0; }

 private:
  static constexpr std::int32_t kNone = -1;      // free node
  static constexpr std::int32_t kTerminal = -2;  // parent is the source or the sink
  static constexpr std::int32_t kOrphan = -3;

  struct NodeState {
    std::int64_t terminal = 0;
    std::int32_t parent = kNone;  // arc from this node to its parent, or kNone / kTerminal / kOrphan
    std::uint32_t stamp = 0;      // time at which dist was last known right
    std::uint32_t dist = 0;       // arcs to the terminal of its tree
    std::uint8_t sink_tree = 0;
    std::uint8_t queued = 0;
  };
  struct Arc {
    std::uint32_t head;
    std::int32_t residual;
  };

  std::uint32_t head_of(std::int32_t arc) const { return arcs_[static_cast<std::uint32_t>(arc)].head; }
  std::int32_t& residual(std::uint32_t arc) { return arcs_[arc].residual; }

  // Arcs leaving each node, grouped by node (compressed sparse rows of arc indices).
  void build_adjacency() {
    const std::size_t n = nodes_.size();
    first_.assign(n + 1, 0);
    for (const Arc& a : arcs_) ++first_[a.head + 1];  // arc a ^ 1 leaves a's head
    for (std::size_t i = 0; i < n; ++i) first_[i + 1] += first_[i];
    out_.resize(arcs_.size());
    cursor_.assign(first_.begin(), first_.end() - 1);
    for (std::uint32_t a = 0; a < arcs_.size(); ++a) out_[cursor_[arcs_[a ^ 1].head]++] = a;
  }

  // Flow along the paths source -> i -> j -> sink, before any tree is grown: most of a move's flow
  // takes such a path, and a tree augmentation per path would cost far more.
  void push_along_short_paths() {
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      std::int64_t& from_source = nodes_[i].terminal;
      for (std::uint32_t k = first_[i]; k < first_[i + 1] && from_source > 0; ++k) {
        const std::uint32_t a = out_[k];
        std::int64_t& to_sink = nodes_[arcs_[a].head].terminal;
        if (arcs_[a].residual == 0 || to_sink >= 0) continue;
        const std::int64_t pushed = std::min({from_source, -to_sink, std::int64_t{arcs_[a].residual}});
        from_source -= pushed;
        to_sink += pushed;
        arcs_[a].residual -= static_cast<std::int32_t>(pushed);
        arcs_[a ^ 1].residual += static_cast<std::int32_t>(pushed);
      }
    }
  }

  void make_active(std::uint32_t i) {
    if (!nodes_[i].queued) {
      nodes_[i].queued = 1;
      queue_.push_back(i);
    }
  }
  void make_orphan(std::uint32_t i) {
    nodes_[i].parent = kOrphan;
    orphans_.push_back(i);
  }

  void grow_augment_adopt() {
    queue_.clear();
    queue_head_ = 0;
    time_ = 0;
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      NodeState& node = nodes_[i];
      if (node.terminal == 0) continue;
      node.parent = kTerminal;
      node.sink_tree = node.terminal < 0;
      node.dist = 1;
      make_active(i);
    }
    std::int64_t current = -1;  // node kept for another growth step after an augmentation
    for (;;) {
      std::uint32_t i;
      if (current >= 0 && nodes_[static_cast<std::size_t>(current)].parent != kNone) {
        i = static_cast<std::uint32_t>(current);
      } else {
        current = -1;
        if (queue_head_ == queue_.size()) break;
        i = queue_[queue_head_++];
        nodes_[i].queued = 0;
        if (queue_head_ > 4096 && queue_head_ * 2 > queue_.size()) {
          queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(queue_head_));
          queue_head_ = 0;
        }
        if (nodes_[i].parent == kNone) continue;
      }
      // Grow the tree of i; stop at the first arc that reaches the other tree.
      std::int64_t middle = -1;  // arc from the source-tree side to the sink-tree side
      const NodeState& grower = nodes_[i];
      const bool sink = grower.sink_tree != 0;
      for (std::uint32_t k = first_[i]; k < first_[i + 1]; ++k) {
        const std::uint32_t a = out_[k];
        if ((sink ? arcs_[a ^ 1].residual : arcs_[a].residual) == 0) continue;
        const std::uint32_t j = arcs_[a].head;
        NodeState& next = nodes_[j];
        if (next.parent == kNone) {
          next.sink_tree = sink;
          next.parent = static_cast<std::int32_t>(a ^ 1);
          next.stamp = grower.stamp;
          next.dist = grower.dist + 1;
          make_active(j);
        } else if (next.sink_tree != sink) {
          middle = sink ? (a ^ 1) : a;
          break;
        } else if (next.stamp <= grower.stamp && next.dist > grower.dist) {
          next.parent = static_cast<std::int32_t>(a ^ 1);
          next.stamp = grower.stamp;
          next.dist = grower.dist + 1;
        }
      }
      ++time_;
      if (middle < 0) {
        current = -1;
        continue;
      }
      current = i;
      augment(static_cast<std::uint32_t>(middle));
      adopt();
    }
  }

  void augment(std::uint32_t middle) {
    const std::uint32_t u = arcs_[middle ^ 1].head, v = arcs_[middle].head;
    // Source side: flow runs parent -> x, on the reverse of x's parent arc.
    std::int64_t bottleneck = arcs_[middle].residual;
    std::uint32_t x = u;
    for (std::int32_t p; (p = nodes_[x].parent) != kTerminal; x = head_of(p))
      bottleneck = std::min<std::int64_t>(bottleneck, arcs_[static_cast<std::uint32_t>(p) ^ 1].residual);
    bottleneck = std::min(bottleneck, nodes_[x].terminal);
    // Sink side: flow runs x -> parent, on x's parent arc.
    for (x = v; nodes_[x].parent != kTerminal; x = head_of(nodes_[x].parent))
      bottleneck = std::min<std::int64_t>(bottleneck, arcs_[static_cast<std::uint32_t>(nodes_[x].parent)].residual);
    bottleneck = std::min(bottleneck, -nodes_[x].terminal);

    const auto flow = static_cast<std::int32_t>(bottleneck);
    residual(middle) -= flow;
    residual(middle ^ 1) += flow;
    for (x = u;;) {
      NodeState& node = nodes_[x];
      if (node.parent == kTerminal) {
        node.terminal -= bottleneck;
        if (node.terminal == 0) make_orphan(x);
        break;
      }
      const auto a = static_cast<std::uint32_t>(node.parent);
      residual(a) += flow;
      residual(a ^ 1) -= flow;
      const std::uint32_t next = arcs_[a].head;
      if (arcs_[a ^ 1].residual == 0) make_orphan(x);
      x = next;
    }
    for (x = v;;) {
      NodeState& node = nodes_[x];
      if (node.parent == kTerminal) {
        node.terminal += bottleneck;
        if (node.terminal == 0) make_orphan(x);
        break;
      }
      const auto a = static_cast<std::uint32_t>(node.parent);
      residual(a) -= flow;
      residual(a ^ 1) += flow;
      const std::uint32_t next = arcs_[a].head;
      if (arcs_[a].residual == 0) make_orphan(x);
      x = next;
    }
  }

  void adopt() {
    while (!orphans_.empty()) {
      const std::uint32_t x = orphans_.back();
      orphans_.pop_back();
      const bool sink = nodes_[x].sink_tree != 0;
      // Look for a new parent in the same tree whose path to the terminal is intact.
      std::int32_t best_arc = kNone;
      std::uint32_t best_dist = std::numeric_limits<std::uint32_t>::max();
      for (std::uint32_t k = first_[x]; k < first_[x + 1]; ++k) {
        const std::uint32_t a = out_[k];
        if ((sink ? arcs_[a].residual : arcs_[a ^ 1].residual) == 0) continue;
        const std::uint32_t j = arcs_[a].head;
        if (nodes_[j].parent == kNone || (nodes_[j].sink_tree != 0) != sink) continue;
        // Walk j's path towards its root.
        std::uint32_t d = 0, y = j;
        bool rooted = false;
        for (;;) {
          NodeState& on_path = nodes_[y];
          if (on_path.stamp == time_) {
            d += on_path.dist;
            rooted = true;
            break;
          }
          const std::int32_t p = on_path.parent;
          ++d;
          if (p == kTerminal) {
            on_path.stamp = time_;
            on_path.dist = 1;
            rooted = true;
            break;
          }
          if (p == kOrphan || p == kNone) break;
          y = head_of(p);
        }
        if (!rooted) continue;
        if (d < best_dist) {
          best_dist = d;
          best_arc = static_cast<std::int32_t>(a);
        }
        // Cache distances along the path just walked.
        for (y = j; nodes_[y].stamp != time_; y = head_of(nodes_[y].parent)) {
          nodes_[y].stamp = time_;
          nodes_[y].dist = d--;
        }
      }
      NodeState& orphan = nodes_[x];
      if (best_arc != kNone) {
        orphan.parent = best_arc;
        orphan.stamp = time_;
        orphan.dist = best_dist + 1;
        continue;
      }
      // No parent: x becomes free; its tree neighbours may grow into it again.
      orphan.parent = kNone;
      for (std::uint32_t k = first_[x]; k < first_[x + 1]; ++k) {
        const std::uint32_t a = out_[k];
        const std::uint32_t j = arcs_[a].head;
        const NodeState& neighbour = nodes_[j];
        if (neighbour.parent == kNone || (neighbour.sink_tree != 0) != sink) continue;
        if ((sink ? arcs_[a].residual : arcs_[a ^ 1].residual) > 0) make_active(j);
        if (neighbour.parent >= 0 && head_of(neighbour.parent) == x) make_orphan(j);
      }
    }
  }

  void mark_source_reachable() {
    reachable_.assign(nodes_.size(), 0);
    queue_.clear();
    for (std::uint32_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].terminal > 0) {
        reachable_[i] = 1;
        queue_.push_back(i);
      }
    for (std::size_t q = 0; q < queue_.size(); ++q) {
      const std::uint32_t i = queue_[q];
      for (std::uint32_t k = first_[i]; k < first_[i + 1]; ++k) {
        const Arc& arc = arcs_[out_[k]];
        if (arc.residual > 0 && !reachable_[arc.head]) {
          reachable_[arc.head] = 1;
          queue_.push_back(arc.head);
        }
      }
    }
  }

  std::vector<NodeState> nodes_;
  std::vector<Arc> arcs_;  // arcs 2e and 2e + 1: edge e and its reverse
  std::vector<std::uint32_t> first_, cursor_, out_;
  std::vector<std::uint8_t> reachable_;
  std::vector<std::uint32_t> queue_, orphans_;
  std::size_t queue_head_ = 0;
  std::uint32_t time_ = 0;
};

}  // namespace utx::nodes
