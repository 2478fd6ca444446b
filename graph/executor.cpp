#include "graph/executor.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <set>

#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "graph/cache_key.h"
#include "graph/node_checks.h"

namespace utx::graph {

namespace {

using Clock = std::chrono::steady_clock;
namespace flow = tbb::flow;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// All threads of the process together.
double process_cpu_seconds() {
  timespec t{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0) return 0.0;
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

std::string output_key(const std::string& node, const std::string& port) { return node + "." + port; }

// One tile on its way through the graph. Every flow message is a pointer to it.
struct TileState {
  std::size_t slot = 0;   // the order of entering the graph: the key that joins a tile's branches
  std::size_t index = 0;  // position in TileSource::tile_ids; kNoTile once the source ran dry
  static constexpr std::size_t kNoTile = static_cast<std::size_t>(-1);
  std::string id;
  Clock::time_point entered;
  std::atomic<int> status{static_cast<int>(TileStatus::Done)};  // Done until something goes wrong
  std::mutex mutex;  // guards packets, failed_node, error
  std::map<std::string, Packet> packets;  // per-tile sources by name, node outputs as "node.port"
  std::string failed_node;
  std::string error;
  std::vector<NodeRun> runs;                   // one slot per per-tile node, each written by its node only
  std::vector<std::atomic<int>> unfinished_consumers;  // per per-tile node
  std::atomic<int> unfinished_sinks{0};

  TileStatus current() const { return static_cast<TileStatus>(status.load()); }
  bool live() const { return current() == TileStatus::Done; }
  // The first failure or cancellation wins; later ones are consequences.
  void mark(TileStatus s, const std::string& node = {}, const std::string& why = {}) {
    int expected = static_cast<int>(TileStatus::Done);
    if (status.compare_exchange_strong(expected, static_cast<int>(s))) {
      std::lock_guard lock(mutex);
      failed_node = node;
      error = why;
    }
  }
};
using TileMsg = std::shared_ptr<TileState>;

// A per-tile node and how it is wired, precomputed once per run.
struct TileNodePlan {
  const PipelineNode* node = nullptr;
  const Node* instance = nullptr;
  std::uint64_t cache_key = 0;
  std::vector<std::size_t> producers;      // per-tile node indices it reads from (distinct, sorted)
  std::set<std::string> consumed_outputs;  // "node.port" of its outputs that a per-tile node reads
  int consumers = 0;                       // per-tile nodes reading from it
  // "node.port" inputs that no other input in the pipeline reads: moved from the tile's packets to
  // this node, so that its ctx.take() gets the value itself instead of a copy.
  std::set<std::string> handed_over;
};

// Shared by all bodies (TBB copies bodies, so they hold a pointer to this).
struct RunState {
  const Pipeline* pipeline = nullptr;
  const ExecutorOptions* options = nullptr;
  const std::map<std::string, Packet>* global_packets = nullptr;  // sources and global outputs
  const TileSource* tiles = nullptr;
  std::vector<TileNodePlan> plan;
  std::vector<TileReport>* reports = nullptr;
  std::atomic<bool> stop{false};  // on_error: stop, after a failure
  std::atomic<std::size_t> next_tile{0};  // TileSource::next unset: tiles in order
  std::atomic<std::size_t> next_slot{0};
  std::atomic<bool> source_dry{false};
  std::mutex done_mutex;  // serialises on_tile_done; guards claim_error
  std::string claim_error;  // TileSource::next failed: the run ends with this failure
  int sinks = 0;

  bool cancel_requested() const { return options->cancel != nullptr && options->cancel->load(); }
  bool stopping() const { return stop.load() || cancel_requested(); }
  ProgressSink* progress() const { return options->progress; }
};

// Calls process() with the inputs gathered for one tile (or for the run, for a global node).
// Returns the status and fills `run`; on success, `outputs` holds every declared output.
NodeRunStatus invoke(const PipelineNode& node, const Node& instance, std::uint64_t cache_key, const std::string& tile_id,
                     std::map<std::string, Packet> inputs, const ExecutorOptions& options, NodeRun& run,
                     std::map<std::string, Packet>& outputs) {
  run.node = node.name;
  ProgressFn progress_fn;
  if (options.progress != nullptr) progress_fn = [sink = options.progress](const ProgressEvent& e) { sink->progress(e); };
  NodeContext ctx(node.name, tile_id, &node.params, std::move(inputs), std::move(progress_fn), options.cancel);
  ctx.set_share(options.share);
  ctx.set_cache_key(cache_key);
  if (options.progress != nullptr) options.progress->node_started(node.name, tile_id);
  const auto start = Clock::now();
  try {
    instance.process(ctx);
    Diagnostics missing;
    check_outputs(*node.descriptor, ctx.outputs(), missing);
    if (!missing.empty()) throw std::logic_error(missing.items().front().message);
    run.status = NodeRunStatus::Ok;
    outputs = std::move(ctx.outputs());
  } catch (const Cancelled&) {
    run.status = NodeRunStatus::Cancelled;
  } catch (const std::exception& e) {
    run.status = NodeRunStatus::Failed;
    run.error = e.what();
  } catch (...) {
    run.status = NodeRunStatus::Failed;
    run.error = "unknown exception";
  }
  run.seconds = seconds_since(start);
  run.stats = ctx.stats();
  run.warnings = ctx.warnings();
  if (options.progress != nullptr) options.progress->node_finished(node.name, tile_id, run.status);
  return run.status;
}

// Emits one slot per tile that may enter; which tile fills it is decided behind the limiter (in
// AdmitBody), when there is room for it: input_node holds one message ahead, and a tile claimed
// there would wait while another process of a distributed run has room for it.
struct TileSourceBody {
  RunState* state;
  TileMsg operator()(tbb::flow_control& control) const {
    if (state->source_dry.load() || state->stopping()) {
      control.stop();
      return {};
    }
    auto tile = std::make_shared<TileState>();
    tile->slot = state->next_slot.fetch_add(1);
    tile->runs.resize(state->plan.size());
    tile->unfinished_consumers = std::vector<std::atomic<int>>(state->plan.size());
    for (std::size_t i = 0; i < state->plan.size(); ++i) {
      tile->runs[i].node = state->plan[i].node->name;
      tile->unfinished_consumers[i].store(state->plan[i].consumers);
    }
    tile->unfinished_sinks.store(state->sinks);
    return tile;
  }
};

std::optional<std::size_t> claim_tile(RunState& state) {
  if (state.tiles->next) {
    const std::optional<std::size_t> index = state.tiles->next();
    if (index && *index >= state.tiles->tile_ids.size())
      throw std::out_of_range("TileSource::next gave tile " + std::to_string(*index) + " of " +
                              std::to_string(state.tiles->tile_ids.size()));
    return index;
  }
  const std::size_t index = state.next_tile.fetch_add(1);
  if (index >= state.tiles->tile_ids.size()) return std::nullopt;
  return index;
}

// First stage behind the limiter: the slot gets its tile (or none when the run is stopping or no
// tile is left), and the tile is loaded.
struct AdmitBody {
  RunState* state;
  TileMsg operator()(TileMsg tile) const {
    tile->entered = Clock::now();
    tile->index = TileState::kNoTile;
    if (!state->stopping()) {
      try {
        if (const auto index = claim_tile(*state)) tile->index = *index;
      } catch (const std::exception& e) {
        // No tile to name: the run itself cannot go on.
        state->stop.store(true);
        std::lock_guard lock(state->done_mutex);
        if (state->claim_error.empty()) state->claim_error = e.what();
      }
    }
    if (tile->index == TileState::kNoTile) {
      state->source_dry.store(true);
      tile->status.store(static_cast<int>(TileStatus::NotRun));
      return tile;
    }
    tile->id = state->tiles->tile_ids[tile->index];
    try {
      if (state->tiles->load) tile->packets = state->tiles->load(tile->id);
      for (const auto& source : state->pipeline->sources)
        if (source.scope == Scope::PerTile && !tile->packets.contains(source.name))
          throw std::invalid_argument("no packet for per-tile source '" + source.name + "'");
    } catch (const std::exception& e) {
      tile->mark(TileStatus::Failed, kTileSourceNode, e.what());
      if (state->pipeline->on_error == OnError::Stop) state->stop.store(true);
    }
    return tile;
  }
};

struct TileNodeBody {
  RunState* state;
  std::size_t index;

  TileMsg operator()(TileMsg tile) const {
    const TileNodePlan& plan = state->plan[index];
    NodeRun& run = tile->runs[index];
    if (tile->live() && state->cancel_requested()) tile->mark(TileStatus::Cancelled);
    if (tile->live()) execute(plan, *tile, run);
    release_inputs(plan, *tile);
    return tile;
  }

  void execute(const TileNodePlan& plan, TileState& tile, NodeRun& run) const {
    std::map<std::string, Packet> inputs;
    {
      std::lock_guard lock(tile.mutex);
      for (const auto& [port, c] : plan.node->inputs) {
        const std::string key = c.from_source ? c.node : output_key(c.node, c.port);
        auto it = tile.packets.find(key);
        if (it != tile.packets.end()) {
          if (plan.handed_over.contains(key)) {
            inputs[port] = std::move(it->second);
            tile.packets.erase(it);
          } else {
            inputs[port] = it->second;
          }
          continue;
        }
        auto global = state->global_packets->find(key);
        if (global != state->global_packets->end()) inputs[port] = global->second;
      }
    }
    std::map<std::string, Packet> outputs;
    const NodeRunStatus status = invoke(*plan.node, *plan.instance, plan.cache_key, tile.id, std::move(inputs), *state->options, run, outputs);
    if (status == NodeRunStatus::Failed) {
      tile.mark(TileStatus::Failed, plan.node->name, run.error);
      if (state->pipeline->on_error == OnError::Stop) state->stop.store(true);
    } else if (status == NodeRunStatus::Cancelled) {
      tile.mark(TileStatus::Cancelled);
    } else {
      std::lock_guard lock(tile.mutex);
      for (auto& [port, packet] : outputs) tile.packets[output_key(plan.node->name, port)] = std::move(packet);
    }
  }

  // A producer's consumed outputs are dropped once its last consumer is through, so a tile
  // holds only what is still needed.
  void release_inputs(const TileNodePlan& plan, TileState& tile) const {
    for (std::size_t producer : plan.producers) {
      if (tile.unfinished_consumers[producer].fetch_sub(1) != 1) continue;
      std::lock_guard lock(tile.mutex);
      for (const auto& key : state->plan[producer].consumed_outputs) tile.packets.erase(key);
    }
  }
};

using DoneNode = flow::multifunction_node<TileMsg, std::tuple<flow::continue_msg>>;

struct TileDoneBody {
  RunState* state;
  void operator()(const TileMsg& tile, DoneNode::output_ports_type& ports) const {
    if (tile->unfinished_sinks.fetch_sub(1) > 1) return;  // another branch of this tile is still running
    if (tile->index == TileState::kNoTile) {
      std::get<0>(ports).try_put(flow::continue_msg());
      return;
    }
    TileReport& report = (*state->reports)[tile->index];
    report.status = tile->current();
    if (report.status != TileStatus::NotRun) {
      report.seconds = seconds_since(tile->entered);
      report.rank = state->options->share != nullptr ? state->options->share->rank() : 0;
      report.nodes = std::move(tile->runs);
      std::lock_guard lock(tile->mutex);
      report.failed_node = tile->failed_node;
      report.error = tile->error;
    }
    if (report.status != TileStatus::NotRun) {
      std::lock_guard lock(state->done_mutex);
      const KeptResults& kept = state->options->kept_results;
      if (kept.store != nullptr || state->options->on_tile_done) {
        try {
          if (kept.store != nullptr) {
            const std::uint64_t key = kept.keys->at(tile->id);
            if (report.status == TileStatus::Done) kept.store->store_key(tile->id, key);
            else kept.store->drop_outdated(tile->id, key);
          }
          if (state->options->on_tile_done) state->options->on_tile_done(TileOutcome{report, tile->index, tile->packets});
        } catch (const std::exception& e) {
          if (report.status == TileStatus::Failed) {
            // Keep the node's failure first: it is the cause the user has to act on.
            report.error += "; recording the failure also failed: " + std::string(e.what());
          } else {
            report.status = TileStatus::Failed;
            report.failed_node = "<on_tile_done>";
            report.error = e.what();
          }
        }
      }
      if (state->progress() != nullptr) state->progress()->tile_finished(tile->id, report.status);
    }
    {
      std::lock_guard lock(tile->mutex);
      tile->packets.clear();
    }
    std::get<0>(ports).try_put(flow::continue_msg());  // frees a limiter slot
  }
};

using JoinNode = flow::join_node<std::tuple<TileMsg, TileMsg>, flow::key_matching<std::size_t>>;
using MergeNode = flow::function_node<std::tuple<TileMsg, TileMsg>, TileMsg>;
using TileNode = flow::function_node<TileMsg, TileMsg>;

std::size_t tile_key(const TileMsg& tile) { return tile->slot; }

// The global nodes in dependency order. In a distributed run, a node rank 0 produces alone
// (NodeType::produced_on_first_rank) comes as early as its inputs allow on rank 0 and as late as
// possible on the other ranks: they do the shared work meanwhile instead of waiting for it.
std::vector<const PipelineNode*> global_order(const Pipeline& pipeline, const WorkShare* share) {
  std::vector<const PipelineNode*> pending, order;
  for (const auto& node : pipeline.nodes)
    if (node.scope() == Scope::Global) pending.push_back(&node);
  if (share == nullptr || share->ranks() == 1) return pending;
  const bool first_rank = share->rank() == 0;
  std::set<std::string> done;
  const auto ready = [&](const PipelineNode* node) {
    for (const auto& [port, c] : node->inputs)
      if (!c.from_source && !done.contains(c.node)) return false;
    return true;
  };
  while (!pending.empty()) {
    auto pick = std::find_if(pending.begin(), pending.end(), [&](const PipelineNode* n) {
      return ready(n) && n->descriptor->produced_on_first_rank == first_rank;
    });
    // Pipeline order is a dependency order, so the first ready node always exists.
    if (pick == pending.end()) pick = std::find_if(pending.begin(), pending.end(), ready);
    if (pick == pending.end()) pick = pending.begin();
    done.insert((*pick)->name);
    order.push_back(*pick);
    pending.erase(pick);
  }
  return order;
}

// One call of Executor::run, step by step; every step that can end the run says so by returning
// false after writing report.failure (or seeing a cancel).
class RunSteps {
 public:
  RunSteps(const Pipeline& pipeline, const TileSource& tiles, const ExecutorOptions& options,
           std::map<std::string, Packet>& global_outputs)
      : pipeline_(pipeline), tiles_(tiles), options_(options), global_outputs_(global_outputs),
        keys_(node_cache_keys(pipeline)) {}

  RunReport& report() { return report_; }
  bool cancelled() const { return options_.cancel != nullptr && options_.cancel->load(); }

  void start() {
    report_.pipeline = pipeline_.name;
    report_.tiles.resize(tiles_.tile_ids.size());
    for (std::size_t i = 0; i < tiles_.tile_ids.size(); ++i) report_.tiles[i].tile = tiles_.tile_ids[i];
    if (options_.progress != nullptr) options_.progress->run_started(pipeline_.name, tiles_.tile_ids.size());
  }

  RunReport finish() {
    report_.cancelled = cancelled();
    report_.seconds = seconds_since(started_);
    if (options_.progress != nullptr) options_.progress->run_finished(report_);
    return std::move(report_);
  }

  bool create_nodes() {
    for (const auto& node : pipeline_.nodes) {
      try {
        instances_[node.name] = node.descriptor->create(node.params);
        if (!instances_[node.name]) throw std::logic_error("create() returned nothing");
      } catch (const std::exception& e) {
        report_.failure = "cannot create node '" + node.name + "' (" + node.descriptor->type + "/" +
                          node.descriptor->impl + "): " + e.what();
        return false;
      }
    }
    return true;
  }

  bool take_global_sources(const std::map<std::string, Packet>& sources) {
    shared_ = sources;
    for (const auto& source : pipeline_.sources) {
      if (source.scope != Scope::Global || sources.contains(source.name)) continue;
      bool used = false;
      for (const auto& node : pipeline_.nodes)
        for (const auto& [port, c] : node.inputs) used = used || (c.from_source && c.node == source.name);
      if (used) {
        report_.failure = "no packet for global source '" + source.name + "'";
        return false;
      }
    }
    return true;
  }

  // Global nodes run once each, in dependency order; without tiles, only those an after-tiles
  // node depends on are worth running.
  bool run_global_nodes() {
    std::set<std::string> needed_without_tiles;
    for (auto it = pipeline_.nodes.rbegin(); it != pipeline_.nodes.rend(); ++it)
      if (it->scope() == Scope::AfterTiles || needed_without_tiles.contains(it->name)) {
        needed_without_tiles.insert(it->name);
        for (const auto& [port, c] : it->inputs)
          if (!c.from_source) needed_without_tiles.insert(c.node);
      }
    std::vector<const PipelineNode*> global_nodes;
    for (const PipelineNode* node : global_order(pipeline_, options_.share))
      if (!tiles_.tile_ids.empty() || needed_without_tiles.contains(node->name)) global_nodes.push_back(node);
    if (options_.share != nullptr && options_.share->ranks() > 1) {
      // The ranks' collectives must meet in the same order: one node at a time, in global_order.
      for (const PipelineNode* node : global_nodes)
        if (!run_once(*node)) return false;
      return true;
    }
    return run_in_waves(std::move(global_nodes));
  }

  // Nodes that do not depend on each other run together: each alone leaves a core idle through its
  // serial parts (mesh loading, writing files). Runs are reported wave by wave, each wave in
  // pipeline order; a failure ends the run once its wave is through.
  bool run_in_waves(std::vector<const PipelineNode*> pending) {
    std::set<std::string> done;
    while (!pending.empty()) {
      if (cancelled()) return false;
      std::vector<const PipelineNode*> wave, later;
      for (const PipelineNode* node : pending) {
        bool ready = true;
        for (const auto& [port, c] : node->inputs) ready = ready && (c.from_source || done.contains(c.node));
        (ready ? wave : later).push_back(node);
      }
      if (wave.empty()) {  // cannot happen: pipeline order is a dependency order
        wave.push_back(later.front());
        later.erase(later.begin());
      }
      std::vector<std::map<std::string, Packet>> inputs, outputs(wave.size());
      for (const PipelineNode* node : wave) inputs.push_back(inputs_of(*node));
      std::vector<NodeRun> runs(wave.size());
      tbb::task_group group;
      for (std::size_t i = 0; i < wave.size(); ++i)
        group.run([&, i] { invoke_node(*wave[i], std::move(inputs[i]), runs[i], outputs[i]); });
      group.wait();
      bool ok = true;
      for (std::size_t i = 0; i < wave.size(); ++i) {
        ok = commit(*wave[i], std::move(runs[i]), outputs[i]) && ok;
        done.insert(wave[i]->name);
      }
      if (!ok) return false;
      pending = std::move(later);
    }
    return true;
  }

  // Which per-tile node feeds which, which outputs a single reader may take over, and how many
  // branches end a tile.
  void plan_tile_nodes(RunState& state) {
    state.pipeline = &pipeline_;
    state.options = &options_;
    state.global_packets = &shared_;
    state.tiles = &tiles_;
    state.reports = &report_.tiles;
    std::map<std::string, std::size_t> tile_node_index;
    for (const auto& node : pipeline_.nodes)
      if (node.scope() == Scope::PerTile) {
        tile_node_index[node.name] = state.plan.size();
        state.plan.push_back({&node, instances_[node.name].get(), keys_.at(node.name), {}, {}, 0, {}});
      }
    std::map<std::string, int> readers;  // per-tile output -> input ports reading it
    for (const auto& plan : state.plan)
      for (const auto& [port, c] : plan.node->inputs)
        if (!c.from_source && tile_node_index.contains(c.node)) ++readers[output_key(c.node, c.port)];
    for (auto& plan : state.plan) {
      for (const auto& [port, c] : plan.node->inputs)
        if (!c.from_source && tile_node_index.contains(c.node) && readers.at(output_key(c.node, c.port)) == 1)
          plan.handed_over.insert(output_key(c.node, c.port));
      std::set<std::size_t> producers;
      for (const auto& [port, c] : plan.node->inputs) {
        if (c.from_source || !tile_node_index.contains(c.node)) continue;
        const std::size_t p = tile_node_index.at(c.node);
        producers.insert(p);
        state.plan[p].consumed_outputs.insert(output_key(c.node, c.port));
      }
      plan.producers.assign(producers.begin(), producers.end());
      for (std::size_t p : plan.producers) ++state.plan[p].consumers;
    }
    for (const auto& plan : state.plan) state.sinks += plan.consumers == 0 ? 1 : 0;
    if (state.plan.empty()) state.sinks = 1;  // the admit node itself then completes the tile
  }

  // The flow graph of the per-tile nodes, fed through a limiter of tiles in flight; returns when
  // every tile is through.
  void run_tile_graph(RunState& state) {
    const int in_flight = options_.max_tiles_in_flight > 0 ? options_.max_tiles_in_flight : pipeline_.max_tiles_in_flight;
    flow::graph g;
    flow::input_node<TileMsg> source(g, TileSourceBody{&state});
    flow::limiter_node<TileMsg> limiter(g, static_cast<std::size_t>(in_flight));
    TileNode admit(g, flow::unlimited, AdmitBody{&state});
    DoneNode done(g, flow::unlimited, TileDoneBody{&state});
    flow::make_edge(source, limiter);
    flow::make_edge(limiter, admit);
    flow::make_edge(flow::output_port<0>(done), limiter.decrementer());

    std::vector<std::unique_ptr<TileNode>> nodes;
    std::vector<std::unique_ptr<JoinNode>> joins;
    std::vector<std::unique_ptr<MergeNode>> merges;
    for (std::size_t i = 0; i < state.plan.size(); ++i)
      nodes.push_back(std::make_unique<TileNode>(g, static_cast<std::size_t>(state.plan[i].node->descriptor->concurrency),
                                                 TileNodeBody{&state, i}));
    for (std::size_t i = 0; i < state.plan.size(); ++i) {
      const auto& producers = state.plan[i].producers;
      if (producers.empty()) {
        flow::make_edge(admit, *nodes[i]);
        continue;
      }
      // Fan-in: binary key-matching joins chained, each followed by a merge back to one message.
      flow::sender<TileMsg>* upstream = nodes[producers[0]].get();
      for (std::size_t k = 1; k < producers.size(); ++k) {
        joins.push_back(std::make_unique<JoinNode>(g, tile_key, tile_key));
        merges.push_back(std::make_unique<MergeNode>(
            g, flow::unlimited, [](const std::tuple<TileMsg, TileMsg>& pair) { return std::get<0>(pair); }));
        flow::make_edge(*upstream, flow::input_port<0>(*joins.back()));
        flow::make_edge(*nodes[producers[k]], flow::input_port<1>(*joins.back()));
        flow::make_edge(*joins.back(), *merges.back());
        upstream = merges.back().get();
      }
      flow::make_edge(*upstream, *nodes[i]);
    }
    for (std::size_t i = 0; i < state.plan.size(); ++i)
      if (state.plan[i].consumers == 0) flow::make_edge(*nodes[i], done);
    if (state.plan.empty()) flow::make_edge(admit, done);

    const auto phase_start = Clock::now();
    const double cpu_at_start = process_cpu_seconds();
    source.activate();
    g.wait_for_all();
    report_.tile_phase.wall_seconds = seconds_since(phase_start);
    report_.tile_phase.cpu_seconds = process_cpu_seconds() - cpu_at_start;
    // The arena's workers, fewer where the run limits them (--threads sets a global_control).
    report_.tile_phase.threads = static_cast<int>(std::min<std::size_t>(
        static_cast<std::size_t>(tbb::this_task_arena::max_concurrency()),
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  }

  bool end_tile_phase(const RunState& state) {
    if (!state.claim_error.empty()) {
      report_.failure = "the tile hand-out failed: " + state.claim_error;
      return false;
    }
    report_.stopped_on_error = state.stop.load();
    if (!options_.after_tile_phase) return true;
    try {
      options_.after_tile_phase();
    } catch (const std::exception& e) {
      report_.failure = std::string("after the tile phase: ") + e.what();
      return false;
    }
    return true;
  }

  void run_after_tiles_nodes() {
    if (report_.stopped_on_error || !options_.run_after_tiles_nodes) return;
    for (const auto& node : pipeline_.nodes)
      if (node.scope() == Scope::AfterTiles && !run_once(node)) return;
  }

 private:
  std::map<std::string, Packet> inputs_of(const PipelineNode& node) const {
    std::map<std::string, Packet> inputs;
    for (const auto& [port, c] : node.inputs)
      inputs[port] = shared_.at(c.from_source ? c.node : output_key(c.node, c.port));
    return inputs;
  }

  void invoke_node(const PipelineNode& node, std::map<std::string, Packet> inputs, NodeRun& run,
                   std::map<std::string, Packet>& outputs) {
    invoke(node, *instances_.at(node.name), keys_.at(node.name), {}, std::move(inputs), options_, run, outputs);
  }

  // Records a global or after-tiles node's run and keeps its outputs; false when the run must end.
  bool commit(const PipelineNode& node, NodeRun run, std::map<std::string, Packet>& outputs) {
    report_.global_nodes.push_back(run);
    if (run.status != NodeRunStatus::Ok) {
      if (run.status == NodeRunStatus::Failed && report_.failure.empty())
        report_.failure = (node.scope() == Scope::Global ? "global node '" : "after-tiles node '") + node.name +
                          "' failed: " + run.error;
      return false;
    }
    for (auto& [port, packet] : outputs) {
      global_outputs_[output_key(node.name, port)] = packet;
      shared_[output_key(node.name, port)] = std::move(packet);
    }
    return true;
  }

  bool run_once(const PipelineNode& node) {
    if (cancelled()) return false;
    NodeRun run;
    std::map<std::string, Packet> outputs;
    invoke_node(node, inputs_of(node), run, outputs);
    return commit(node, std::move(run), outputs);
  }

  const Pipeline& pipeline_;
  const TileSource& tiles_;
  const ExecutorOptions& options_;
  std::map<std::string, Packet>& global_outputs_;
  const std::map<std::string, std::uint64_t> keys_;
  const Clock::time_point started_ = Clock::now();
  RunReport report_;
  std::map<std::string, std::unique_ptr<Node>> instances_;
  std::map<std::string, Packet> shared_;  // global sources and the outputs of the nodes run once
};

}  // namespace

Executor::Executor(const Pipeline& pipeline) : pipeline_(pipeline) {}

RunReport Executor::run(const std::map<std::string, Packet>& global_sources, const TileSource& tiles,
                        const ExecutorOptions& options) {
  global_outputs_.clear();
  RunSteps steps(pipeline_, tiles, options, global_outputs_);
  steps.start();
  if (!steps.create_nodes() || !steps.take_global_sources(global_sources) || !steps.run_global_nodes())
    return steps.finish();
  RunState state;
  steps.plan_tile_nodes(state);
  steps.run_tile_graph(state);
  if (!steps.end_tile_phase(state)) return steps.finish();
  steps.run_after_tiles_nodes();
  return steps.finish();
}

}  // namespace utx::graph
