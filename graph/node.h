#pragma once
// The contract of a node implementation: its descriptor (declared once, the source of validation,
// listings and docs) and the Node interface the executor and NodeHarness call.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <stdexcept>
#include <vector>

#include "graph/interrupter.h"
#include "graph/work_share.h"
#include "graph/packet.h"
#include "graph/param.h"
#include "graph/port.h"

namespace utx::graph {

// Global nodes run once per run, before any tile; their outputs are shared read-only with every
// tile. PerTile nodes run once per tile. AfterTiles nodes run once per run after every tile has
// finished, fed by run sources and global or after-tiles outputs only: what the tiles produced
// they read from the output folder, where tiles a rerun skipped left their results too.
enum class Scope { Global, PerTile, AfterTiles };

class Node;

// Unlimited concurrency: the node may process any number of tiles at once.
inline constexpr int kUnlimited = 0;

// A node type's contract, registered once (Registry::add_type) and shared by every
// implementation: its scope, its ports with their packet types, and the parameters every
// implementation takes. An input that some implementations do without is optional here; an
// implementation that needs it says so (NodeImpl::required_inputs). So one wiring that connects
// every port fits every implementation, and swapping impl needs no rewiring.
struct NodeType {
  std::string type;  // user-facing node type, e.g. "CoarseVisibility"
  std::string doc;   // one paragraph: what the type does, whatever the implementation
  Scope scope = Scope::PerTile;
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<ParamSpec> params;  // shared by every implementation
  // Global only: rank 0 of a distributed run computes it (WorkShare::on_first_rank) while the
  // other ranks do the rest of the global work first, and load it afterwards (docs/distributed.md).
  bool produced_on_first_rank = false;
};

// What an implementation adds to its type's contract (Registry::add_impl).
struct NodeImpl {
  std::string type;
  std::string impl;  // implementation name, e.g. "depth_map"
  int version = 1;   // bump when results change; part of cache keys
  std::string doc;   // one paragraph: how this implementation does it
  std::vector<std::string> required_inputs;  // optional inputs of the type this implementation needs
  std::vector<ParamSpec> params;             // its own, after the type's shared ones
  int concurrency = kUnlimited;
  bool default_impl = false;
  std::function<std::unique_ptr<Node>(const Params&)> create;
};

// One implementation with its type's contract merged in: what validation, the executor, the
// harness and the docs read. inputs are the type's, with `optional` cleared on the ones this
// implementation requires; params are the type's shared ones followed by its own.
struct NodeDescriptor {
  std::string type;  // user-facing node type, e.g. "CoarseVisibility"
  std::string impl;  // implementation name, e.g. "depth_map"
  int version = 1;   // bump when results change; part of cache keys
  std::string doc;   // one paragraph
  Scope scope = Scope::PerTile;
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<ParamSpec> params;
  int concurrency = kUnlimited;  // at most this many tiles inside process() at once
  bool default_impl = false;     // chosen when the pipeline names the type without "impl"
  bool produced_on_first_rank = false;  // NodeType::produced_on_first_rank
  // Builds one instance from validated parameters. The instance is shared by all tiles, so
  // process() must be safe to call concurrently (up to `concurrency` calls at once).
  std::function<std::unique_ptr<Node>(const Params&)> create;
};

// Progress of long work: node, tile, fraction in [0, 1].
struct ProgressEvent {
  std::string node;  // instance name in the pipeline
  std::string tile;  // empty for global nodes
  double fraction = 0;
  std::string message;
};
using ProgressFn = std::function<void(const ProgressEvent&)>;

// What one process() call sees: its inputs, parameters, tile, and where its outputs, statistics
// and warnings go. It is the Interrupter a node hands to its inner functions: progress goes to the
// run's ProgressFn, check_cancelled() throws Cancelled once the run's cancel flag is set.
class NodeContext : public Interrupter {
 public:
  NodeContext(std::string node_name, std::string tile_id, const Params* params,
              std::map<std::string, Packet> inputs, ProgressFn progress = {},
              const std::atomic<bool>* cancel_flag = nullptr)
      : node_name_(std::move(node_name)),
        tile_id_(std::move(tile_id)),
        params_(params),
        inputs_(std::move(inputs)),
        progress_(std::move(progress)),
        cancel_flag_(cancel_flag) {}

  const std::string& node_name() const { return node_name_; }
  const std::string& tile_id() const { return tile_id_; }  // empty for global nodes
  const Params& params() const { return *params_; }

  bool has_input(std::string_view port) const;
  const Packet& input(std::string_view port) const;  // throws std::out_of_range naming the port
  template <class T>
  const T& in(std::string_view port) const {
    return input(port).get<T>();
  }
  template <class T>
  std::shared_ptr<const T> in_ptr(std::string_view port) const {
    return input(port).ptr<T>();
  }
  // The input's value to keep and modify: moved when no other node reads the same output (the
  // executor then hands the packet over), copied otherwise. The port reads as empty afterwards.
  template <class T>
  T take(std::string_view port) {
    return input_to_take(port).take<T>();
  }

  void set_output(std::string port, Packet packet) { outputs_[std::move(port)] = std::move(packet); }
  template <class T>
  void out(std::string port, T value) {
    set_output(std::move(port), Packet::make<T>(std::move(value)));
  }

  // Through the node type's typed port constants (graph/port.h): the type comes with the port.
  template <class T>
  bool has(const Input<T>& port) const {
    return has_input(port.name);
  }
  template <class T>
  const T& in(const Input<T>& port) const {
    return in<T>(port.name);
  }
  template <class T>
  std::shared_ptr<const T> in_ptr(const Input<T>& port) const {
    return in_ptr<T>(port.name);
  }
  template <class T>
  T take(const Input<T>& port) {
    return take<T>(port.name);
  }
  template <class T>
  void out(const Output<T>& port, std::type_identity_t<T> value) {
    out<T>(std::string(port.name), std::move(value));
  }

  // Counts and timings that end up in run.json ("faces": 12034, "undecided_pairs": 311, ...).
  void stat(std::string key, double value) { stats_[std::move(key)] = value; }
  void warn(std::string message) { warnings_.push_back(std::move(message)); }

  void progress(double fraction, std::string_view message) const override;
  bool cancelled() const { return cancel_flag_ != nullptr && cancel_flag_->load(std::memory_order_relaxed); }
  void check_cancelled() const override {
    if (cancelled()) throw Cancelled();
  }

  // How the ranks of a distributed run share a global node's work (docs/distributed.md); the
  // single-process share unless the executor was given another.
  WorkShare& share() const { return *share_; }
  void set_share(WorkShare* share) { share_ = share != nullptr ? share : &single_process_share(); }

  // The node's cache key (graph/cache_key.h): its type, implementation, version, the parameters
  // that affect its result and the keys of what is upstream; run sources enter by name only. A
  // node that keeps a product across runs records this key with it, together with fingerprints of
  // the source data it reads (only the node knows which cameras, meshes or files those are), and
  // reuses the product only while both match.
  std::uint64_t cache_key() const { return cache_key_; }
  void set_cache_key(std::uint64_t key) { cache_key_ = key; }

  std::map<std::string, Packet>& outputs() { return outputs_; }
  const std::map<std::string, double>& stats() const { return stats_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  Packet& input_to_take(std::string_view port);

  std::string node_name_;
  std::string tile_id_;
  const Params* params_;
  std::map<std::string, Packet> inputs_;
  std::map<std::string, Packet> outputs_;
  std::map<std::string, double> stats_;
  std::vector<std::string> warnings_;
  ProgressFn progress_;
  const std::atomic<bool>* cancel_flag_;
  std::uint64_t cache_key_ = 0;
  WorkShare* share_ = &single_process_share();
};

class Node {
 public:
  virtual ~Node() = default;
  // Reads inputs from ctx, sets every declared output. Throwing fails this tile only.
  virtual void process(NodeContext& ctx) const = 0;
};

}  // namespace utx::graph
