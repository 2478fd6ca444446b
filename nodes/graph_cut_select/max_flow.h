#pragma once
// Boykov-Kolmogorov max-flow / min-cut (search trees from both terminals, re-used across
// augmentations) for the binary moves of alpha-expansion, written for this project.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace utx::nodes {

// Boykov-Kolmogorov max-flow over compressed-sparse-row arrays that stay allocated across
// expansions. Node i's terminal arcs are folded into one signed residual `terminal[i]`
// (> 0: residual from the source, < 0: residual to the sink). Each arc a has a sister arc
// (its reverse) and a residual capacity.
class MaxFlow {
 public:
  // Starts a new problem with n nodes; arcs are then given by add_edge and finish_edges.
  void reset(std::size_t n) {
    n_ = n;
    terminal_.assign(n, 0);
    pending_.clear();
  }
  // Source side means x = 0: cost_x1 is paid when the node ends on the sink side (x = 1).
  void set_terminal(std::size_t i, std::int64_t cost_x0, std::int64_t cost_x1) { terminal_[i] = cost_x1 - cost_x0; }
  // Arc from -> to with capacity `capacity`, reverse capacity 0.
  void add_edge(std::uint32_t from, std::uint32_t to, std::int64_t capacity) { pending_.push_back({from, to, capacity}); }

  // Runs the max-flow; afterwards in_source_set(i) tells whether i is reachable from the source in
  // the residual graph (the minimal source side of a minimum cut, the same for every max flow).
  void solve() {
    build_arcs();
    grow_augment_adopt();
    mark_source_reachable();
  }
  bool in_source_set(std::size_t i) const { return reachable_[i] != 0; }

 private:
  static constexpr std::int32_t kNone = -1;      // free node
  static constexpr std::int32_t kTerminal = -2;  // parent is the source or the sink
  static constexpr std::int32_t kOrphan = -3;

  struct PendingEdge {
    std::uint32_t from, to;
    std::int64_t capacity;
  };

  void build_arcs() {
    first_.assign(n_ + 1, 0);
    for (const PendingEdge& e : pending_) {
      ++first_[e.from + 1];
      ++first_[e.to + 1];
    }
    for (std::size_t i = 0; i < n_; ++i) first_[i + 1] += first_[i];
    const std::size_t num_arcs = first_[n_];
    head_.resize(num_arcs);
    sister_.resize(num_arcs);
    residual_.resize(num_arcs);
    cursor_.assign(first_.begin(), first_.end() - 1);
    for (const PendingEdge& e : pending_) {
      const std::uint32_t a = cursor_[e.from]++, b = cursor_[e.to]++;
      head_[a] = e.to;
      head_[b] = e.from;
      sister_[a] = b;
      sister_[b] = a;
      residual_[a] = e.capacity;
      residual_[b] = 0;
    }
  }

  // Only nodes in a tree (parent != kNone) count as in_sink_tree_/source.
  void make_active(std::uint32_t i) {
    if (!queued_[i]) {
      queued_[i] = 1;
      queue_.push_back(i);
    }
  }
  void make_orphan(std::uint32_t i) {
    parent_[i] = kOrphan;
    orphans_.push_back(i);
  }

  void grow_augment_adopt() {
    parent_.assign(n_, kNone);
    sink_tree_.assign(n_, 0);
    queued_.assign(n_, 0);
    stamp_.assign(n_, 0);
    dist_.assign(n_, 0);
    queue_.clear();
    queue_head_ = 0;
    time_ = 0;
    for (std::uint32_t i = 0; i < n_; ++i)
      if (terminal_[i] != 0) {
        parent_[i] = kTerminal;
        sink_tree_[i] = terminal_[i] < 0;
        dist_[i] = 1;
        make_active(i);
      }
    std::int64_t current = -1;  // node kept for another growth step after an augmentation
    for (;;) {
      std::uint32_t i;
      if (current >= 0 && parent_[static_cast<std::size_t>(current)] != kNone) {
        i = static_cast<std::uint32_t>(current);
      } else {
        current = -1;
        if (queue_head_ == queue_.size()) break;
        i = queue_[queue_head_++];
        queued_[i] = 0;
        if (queue_head_ > 4096 && queue_head_ * 2 > queue_.size()) {
          queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(queue_head_));
          queue_head_ = 0;
        }
        if (parent_[i] == kNone) continue;
      }
      // Grow the tree of i; stop at the first arc that reaches the other tree.
      std::int64_t middle = -1;  // arc from the source-tree side to the sink-tree side
      const bool sink = sink_tree_[i] != 0;
      for (std::uint32_t a = first_[i]; a < first_[i + 1]; ++a) {
        const std::uint32_t j = head_[a];
        const std::int64_t cap = sink ? residual_[sister_[a]] : residual_[a];
        if (cap == 0) continue;
        if (parent_[j] == kNone) {
          sink_tree_[j] = sink;
          parent_[j] = static_cast<std::int32_t>(sister_[a]);
          stamp_[j] = stamp_[i];
          dist_[j] = dist_[i] + 1;
          make_active(j);
        } else if (sink_tree_[j] != sink) {
          middle = sink ? sister_[a] : a;
          break;
        } else if (stamp_[j] <= stamp_[i] && dist_[j] > dist_[i]) {
          parent_[j] = static_cast<std::int32_t>(sister_[a]);
          stamp_[j] = stamp_[i];
          dist_[j] = dist_[i] + 1;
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
    const std::uint32_t u = head_[sister_[middle]], v = head_[middle];
    std::int64_t bottleneck = residual_[middle];
    std::uint32_t x = u;
    for (; parent_[x] != kTerminal; x = head_[static_cast<std::uint32_t>(parent_[x])])
      bottleneck = std::min(bottleneck, residual_[sister_[static_cast<std::uint32_t>(parent_[x])]]);
    bottleneck = std::min(bottleneck, terminal_[x]);
    for (x = v; parent_[x] != kTerminal; x = head_[static_cast<std::uint32_t>(parent_[x])])
      bottleneck = std::min(bottleneck, residual_[static_cast<std::uint32_t>(parent_[x])]);
    bottleneck = std::min(bottleneck, -terminal_[x]);

    residual_[middle] -= bottleneck;
    residual_[sister_[middle]] += bottleneck;
    for (x = u;;) {
      const std::int32_t p = parent_[x];
      if (p == kTerminal) {
        terminal_[x] -= bottleneck;
        if (terminal_[x] == 0) make_orphan(x);
        break;
      }
      const std::uint32_t a = static_cast<std::uint32_t>(p);  // x -> parent; flow runs parent -> x
      residual_[a] += bottleneck;
      residual_[sister_[a]] -= bottleneck;
      const std::uint32_t next = head_[a];
      if (residual_[sister_[a]] == 0) make_orphan(x);
      x = next;
    }
    for (x = v;;) {
      const std::int32_t p = parent_[x];
      if (p == kTerminal) {
        terminal_[x] += bottleneck;
        if (terminal_[x] == 0) make_orphan(x);
        break;
      }
      const std::uint32_t a = static_cast<std::uint32_t>(p);  // x -> parent; flow runs x -> parent
      residual_[a] -= bottleneck;
      residual_[sister_[a]] += bottleneck;
      const std::uint32_t next = head_[a];
      if (residual_[a] == 0) make_orphan(x);
      x = next;
    }
  }

  void adopt() {
    while (!orphans_.empty()) {
      const std::uint32_t x = orphans_.back();
      orphans_.pop_back();
      const bool sink = sink_tree_[x] != 0;
      // Look for a new parent in the same tree whose path to the terminal is intact.
      std::int32_t best_arc = kNone;
      std::uint32_t best_dist = std::numeric_limits<std::uint32_t>::max();
      for (std::uint32_t a = first_[x]; a < first_[x + 1]; ++a) {
        const std::uint32_t j = head_[a];
        if (parent_[j] == kNone || (sink_tree_[j] != 0) != sink) continue;
        if ((sink ? residual_[a] : residual_[sister_[a]]) == 0) continue;
        // Walk j's path towards its root.
        std::uint32_t d = 0, y = j;
        bool rooted = false;
        for (;;) {
          if (stamp_[y] == time_) {
            d += dist_[y];
            rooted = true;
            break;
          }
          const std::int32_t p = parent_[y];
          ++d;
          if (p == kTerminal) {
            stamp_[y] = time_;
            dist_[y] = 1;
            rooted = true;
            break;
          }
          if (p == kOrphan || p == kNone) break;
          y = head_[static_cast<std::uint32_t>(p)];
        }
        if (!rooted) continue;
        if (d < best_dist) {
          best_dist = d;
          best_arc = static_cast<std::int32_t>(a);
        }
        // Cache distances along the path just walked.
        for (y = j; stamp_[y] != time_; y = head_[static_cast<std::uint32_t>(parent_[y])]) {
          stamp_[y] = time_;
          dist_[y] = d--;
        }
      }
      if (best_arc != kNone) {
        parent_[x] = best_arc;
        stamp_[x] = time_;
        dist_[x] = best_dist + 1;
        continue;
      }
      // No parent: x becomes free; its tree neighbours may grow into it again.
      parent_[x] = kNone;
      for (std::uint32_t a = first_[x]; a < first_[x + 1]; ++a) {
        const std::uint32_t j = head_[a];
        if (parent_[j] == kNone || (sink_tree_[j] != 0) != sink) continue;
        if ((sink ? residual_[a] : residual_[sister_[a]]) > 0) make_active(j);
        const std::int32_t p = parent_[j];
        if (p >= 0 && head_[static_cast<std::uint32_t>(p)] == x) make_orphan(j);
      }
    }
  }

  void mark_source_reachable() {
    reachable_.assign(n_, 0);
    queue_.clear();
    for (std::uint32_t i = 0; i < n_; ++i)
      if (terminal_[i] > 0) {
        reachable_[i] = 1;
        queue_.push_back(i);
      }
    for (std::size_t q = 0; q < queue_.size(); ++q) {
      const std::uint32_t i = queue_[q];
      for (std::uint32_t a = first_[i]; a < first_[i + 1]; ++a)
        if (residual_[a] > 0 && !reachable_[head_[a]]) {
          reachable_[head_[a]] = 1;
          queue_.push_back(head_[a]);
        }
    }
  }

  std::size_t n_ = 0;
  std::vector<PendingEdge> pending_;
  std::vector<std::uint32_t> first_, cursor_, head_, sister_;
  std::vector<std::int64_t> residual_, terminal_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint8_t> sink_tree_, queued_, reachable_;
  std::vector<std::uint32_t> stamp_, dist_;
  std::vector<std::uint32_t> queue_, orphans_;
  std::size_t queue_head_ = 0;
  std::uint32_t time_ = 0;
};


}  // namespace utx::nodes
