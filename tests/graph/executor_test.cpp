// The executor: results, limiter, concurrency, failures, fail-fast, cancellation, determinism.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <mutex>
#include <thread>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "graph/cache_key.h"
#include "graph/harness.h"
#include "graph/testing/test_nodes.h"

namespace utx::graph::test {
namespace {

using ::testing::HasSubstr;

// Outputs collected through on_tile_done, by tile id.
struct Collected {
  std::mutex mutex;
  std::map<std::string, std::string> texts;
  std::vector<std::string> finish_order;
  ExecutorOptions options() {
    ExecutorOptions o;
    o.on_tile_done = [this](const TileOutcome& t) {
      std::lock_guard lock(mutex);
      finish_order.push_back(t.report.tile);
      auto it = t.outputs.find("text.text");
      if (it != t.outputs.end()) texts[t.report.tile] = it->second.get<TextValue>().text;
    };
    return o;
  }
};

// A bounded spin: yields until `done` or a generous bound, so a broken executor fails the test
// instead of hanging it. (No sleeping: the bound is a count of yields.)
template <class Pred>
void spin_until(Pred done) {
  for (long i = 0; i < 200'000'000 && !done(); ++i) std::this_thread::yield();
}

// Arenas with more threads than this machine's cores need the global worker limit raised.
RunReport run_in_arena(int threads, const Pipeline& p, std::size_t tiles, const ExecutorOptions& options) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  RunReport report;
  arena.execute([&] { report = run_test_pipeline(p, tiles, options); });
  return report;
}

const char* kSumPipeline = R"({"nodes": {
  "base": {"type": "Base", "params": {"factor": 3}, "inputs": {"config": "scene"}},
  "read": {"type": "Read", "params": {"offset": 100}, "inputs": {"tile": "tile"}},
  "twice": {"type": "Read", "params": {"scale": 2}, "inputs": {"tile": "tile"}},
  "sum":  {"type": "Add", "inputs": {"a": "read.value", "b": "base.base", "c": "twice.value"}},
  "text": {"type": "Describe", "inputs": {"value": "sum.sum"}}
}})";

TEST(Executor, ComputesEveryTileThroughJoinsAndGlobals) {
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, kSumPipeline);
  Collected out;
  const RunReport report = run_test_pipeline(p, 5, out.options());
  ASSERT_TRUE(report.ok()) << report.summary();
  // tile ti has value i+1: (i+1 + 100) + 10*3 + 2*(i+1)
  EXPECT_EQ(out.texts.at("t0"), "t0=133");
  EXPECT_EQ(out.texts.at("t4"), "t4=145");
  EXPECT_EQ(out.texts.size(), 5u);
  ASSERT_EQ(report.global_nodes.size(), 1u);
  EXPECT_EQ(report.global_nodes[0].node, "base");
  ASSERT_EQ(report.tiles.size(), 5u);
  EXPECT_EQ(report.tiles[2].tile, "t2");
  ASSERT_EQ(report.tiles[2].nodes.size(), 4u);
  EXPECT_EQ(report.tiles[2].nodes[0].node, "read");
  EXPECT_EQ(report.tiles[2].nodes[0].stats.at("value"), 103);
}

TEST(Executor, HandsAnOutputOverOnlyWhereNoOtherInputReadsIt) {
  // How many references a consumer's input has while it runs: 1 (its own) means the executor handed
  // the packet over, so take() moves; more means another consumer may still read it.
  Registry registry;
  std::mutex mutex;
  std::map<std::string, long> holders;
  std::map<std::string, std::int64_t> values;
  add_hook_node(registry, "Source", "plain", kUnlimited, {"tile"}, {"value"},
                [](NodeContext& ctx) { ctx.out("value", IntValue{41}); });
  for (const std::string name : {"Sole", "Left", "Right"})
    add_hook_node(registry, name, "probe", kUnlimited, {"value"}, {"value"}, [&, name](NodeContext& ctx) {
      const long count = ctx.in_ptr<IntValue>("value").use_count() - 1;  // less the one made here
      const std::int64_t value = ctx.take<IntValue>("value").value;
      std::lock_guard lock(mutex);
      holders[name] = count;
      values[name] = value;
    });
  const Pipeline p = load_test_pipeline(registry, R"({"nodes": {
    "one": {"type": "Source", "inputs": {"tile": "tile"}},
    "two": {"type": "Source", "inputs": {"tile": "tile"}},
    "sole": {"type": "Sole", "inputs": {"value": "one.value"}},
    "left": {"type": "Left", "inputs": {"value": "two.value"}},
    "right": {"type": "Right", "inputs": {"value": "two.value"}}}})");
  const RunReport report = run_test_pipeline(p, 1, {});
  ASSERT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(holders.at("Sole"), 1);
  EXPECT_GE(holders.at("Left"), 2);
  EXPECT_GE(holders.at("Right"), 2);
  for (const auto& [name, value] : values) EXPECT_EQ(value, 41) << name << " read a value taken by another node";
}

TEST(Executor, TileOutputsHoldOnlyUnconsumedPorts) {
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, kSumPipeline);
  std::vector<std::string> keys;
  ExecutorOptions options;
  options.on_tile_done = [&](const TileOutcome& t) {
    if (t.index == 0)
      for (const auto& [k, v] : t.outputs) keys.push_back(k);
  };
  run_test_pipeline(p, 1, options);
  EXPECT_EQ(keys, (std::vector<std::string>{"text.text", "tile"}));
}

TEST(Executor, LimiterBoundsTilesInFlight) {
  constexpr int kLimit = 3;
  std::atomic<int> in_flight{0}, max_in_flight{0}, entered{0};
  Registry registry;
  add_hook_node(registry, "Enter", "count", kUnlimited, {"tile"}, {"value"}, [&](NodeContext&) {
    const int now = ++in_flight;
    ++entered;
    int seen = max_in_flight.load();
    while (now > seen && !max_in_flight.compare_exchange_weak(seen, now)) {
    }
  });
  // The first tile waits here until kLimit tiles entered: the limiter must allow that many,
  // and a broken one would let more in while it waits.
  add_hook_node(registry, "Leave", "count", 1, {"value"}, {"value"}, [&](NodeContext&) {
    spin_until([&] { return entered.load() >= kLimit; });
    --in_flight;
  });
  const Pipeline p = load_test_pipeline(registry, R"({"max_tiles_in_flight": 3, "nodes": {
    "enter": {"type": "Enter", "inputs": {"tile": "tile"}},
    "leave": {"type": "Leave", "inputs": {"value": "enter.value"}}}})");
  const RunReport report = run_in_arena(4, p, 24, {});
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(max_in_flight.load(), kLimit);
  EXPECT_EQ(entered.load(), 24);
}

TEST(Executor, ExecutorOptionOverridesTheFilesLimit) {
  std::atomic<int> in_flight{0}, max_in_flight{0};
  Registry registry;
  add_hook_node(registry, "Enter", "count", kUnlimited, {"tile"}, {"value"}, [&](NodeContext&) {
    const int now = ++in_flight;
    int seen = max_in_flight.load();
    while (now > seen && !max_in_flight.compare_exchange_weak(seen, now)) {
    }
  });
  add_hook_node(registry, "Leave", "count", kUnlimited, {"value"}, {"value"}, [&](NodeContext&) { --in_flight; });
  const Pipeline p = load_test_pipeline(registry, R"({"max_tiles_in_flight": 8, "nodes": {
    "enter": {"type": "Enter", "inputs": {"tile": "tile"}},
    "leave": {"type": "Leave", "inputs": {"value": "enter.value"}}}})");
  ExecutorOptions options;
  options.max_tiles_in_flight = 1;
  run_in_arena(4, p, 16, options);
  EXPECT_EQ(max_in_flight.load(), 1);
}

// At most `concurrency` tiles inside the node at once; the first calls wait until that many are
// inside, so the bound is reached exactly (and exceeded if the executor ignored it).
void expect_concurrency_respected(int concurrency) {
  std::atomic<int> inside{0}, max_inside{0}, entered{0};
  Registry registry;
  add_hook_node(registry, "Start", "plain", kUnlimited, {"tile"}, {"value"}, [](NodeContext&) {});
  add_hook_node(registry, "Probe", "bounded", concurrency, {"value"}, {"value"}, [&](NodeContext&) {
    const int now = ++inside;
    ++entered;
    int seen = max_inside.load();
    while (now > seen && !max_inside.compare_exchange_weak(seen, now)) {
    }
    spin_until([&] { return entered.load() >= concurrency; });
    --inside;
  });
  const Pipeline p = load_test_pipeline(registry, R"({"max_tiles_in_flight": 12, "nodes": {
    "start": {"type": "Start", "inputs": {"tile": "tile"}},
    "probe": {"type": "Probe", "inputs": {"value": "start.value"}}}})");
  const RunReport report = run_in_arena(4, p, 24, {});
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(max_inside.load(), concurrency);
}

TEST(Executor, DeclaredConcurrencyOneIsRespected) { expect_concurrency_respected(1); }
TEST(Executor, DeclaredConcurrencyTwoIsRespected) { expect_concurrency_respected(2); }

TEST(Executor, FailingTileDoesNotStopTheOthers) {
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, kSumPipeline, {R"(read.fail_tiles=["t1", "t3"])"});
  Collected out;
  const RunReport report = run_test_pipeline(p, 6, out.options());
  EXPECT_FALSE(report.ok());
  EXPECT_EQ(report.count(TileStatus::Done), 4u);
  EXPECT_EQ(report.count(TileStatus::Failed), 2u);
  const TileReport& t1 = report.tiles[1];
  EXPECT_EQ(t1.status, TileStatus::Failed);
  EXPECT_EQ(t1.failed_node, "read");
  EXPECT_THAT(t1.error, HasSubstr("asked to fail on t1"));
  // Downstream of the failure is skipped; the independent branch still ran.
  std::map<std::string, NodeRunStatus> status;
  for (const auto& n : t1.nodes) status[n.node] = n.status;
  EXPECT_EQ(status.at("read"), NodeRunStatus::Failed);
  EXPECT_EQ(status.at("sum"), NodeRunStatus::Skipped);
  EXPECT_EQ(status.at("text"), NodeRunStatus::Skipped);
  EXPECT_EQ(out.texts.count("t1"), 0u);
  EXPECT_EQ(out.texts.at("t5"), "t5=148");
  EXPECT_THAT(report.summary(), HasSubstr("tile t3 failed in node read: asked to fail on t3"));
  EXPECT_EQ(report.to_json()["tiles"][3]["failed_node"], "read");
}

// Recording a failed tile can fail too (a full disk fails both): the node's error stays the
// reported cause, with the recording failure after it.
TEST(Executor, FailureOfTheDoneCallbackKeepsTheNodesError) {
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, kSumPipeline, {R"(read.fail_tiles=["t1"])"});
  ExecutorOptions options;
  options.on_tile_done = [](const TileOutcome&) { throw std::runtime_error("cannot write the record: No space left on device"); };
  const RunReport report = run_test_pipeline(p, 2, options);
  EXPECT_EQ(report.tiles[0].failed_node, "<on_tile_done>");
  EXPECT_THAT(report.tiles[0].error, HasSubstr("No space left on device"));
  EXPECT_EQ(report.tiles[1].failed_node, "read");
  EXPECT_THAT(report.tiles[1].error, HasSubstr("asked to fail on t1"));
  EXPECT_THAT(report.tiles[1].error, HasSubstr("recording the failure also failed: cannot write the record"));
}

// Kept tile results in memory, as OUT/tiles/<id>/.utexgen-key keeps them for the app.
class MemoryResults final : public TileResultStore {
 public:
  std::optional<std::uint64_t> stored_key(const std::string& tile) const override {
    auto it = keys.find(tile);
    return it == keys.end() ? std::nullopt : std::optional(it->second);
  }
  void store_key(const std::string& tile, std::uint64_t key) override { keys[tile] = key; }
  void drop_outdated(const std::string& tile, std::optional<std::uint64_t> key) override {
    dropped.push_back(tile);
    if (!key || stored_key(tile) != key) keys.erase(tile);
  }
  std::map<std::string, std::uint64_t> keys;
  std::vector<std::string> dropped;
};

// The framework decides what a rerun computes: only the tiles whose key changed or that did not
// finish; a changed parameter or source field, or force, runs them again.
TEST(Executor, RerunComputesOnlyTheTilesWhoseKeyChangedOrThatFailed) {
  Registry registry;
  register_test_nodes(registry);
  MemoryResults kept;
  std::map<std::string, std::string> source_version = {{"t0", "a"}, {"t1", "a"}, {"t2", "a"}, {"t3", "a"}};
  const TileSourceFields fields = [&](const std::string& tile, core::Fnv1a64& key) { key.field(source_version.at(tile)); };
  const std::vector<std::string> ids = {"t0", "t1", "t2", "t3"};
  const auto run_planned = [&](const Pipeline& p, bool force) {
    const TilePlan plan = plan_tiles(p, ids, fields, kept, force);
    TileSource source = numbered_tiles(ids.size());
    source.tile_ids = plan.to_run;
    ExecutorOptions options;
    options.kept_results = {&kept, &plan.keys};
    Executor executor(p);
    const RunReport report = executor.run({{"scene", Packet::make(TestConfig{10})}}, source, options);
    return std::pair(plan, report);
  };

  const Pipeline failing = load_test_pipeline(registry, kSumPipeline, {R"(read.fail_tiles=["t2"])"});
  const auto [first, first_report] = run_planned(failing, false);
  EXPECT_EQ(first.to_run, ids);
  EXPECT_EQ(first_report.count(TileStatus::Failed), 1u);
  EXPECT_EQ(kept.keys.size(), 3u);
  EXPECT_EQ(kept.dropped, std::vector<std::string>{"t2"});

  // The same pipeline again: only the failed tile runs.
  const auto [again, again_report] = run_planned(failing, false);
  EXPECT_EQ(again.to_run, std::vector<std::string>{"t2"});
  EXPECT_EQ(again.skipped, (std::vector<std::string>{"t0", "t1", "t3"}));

  // One tile's source data changes: that tile runs, with the one that failed.
  source_version["t1"] = "b";
  const auto [edited, edited_report] = run_planned(failing, false);
  EXPECT_EQ(edited.to_run, (std::vector<std::string>{"t1", "t2"}));
  EXPECT_EQ(edited.keys.at("t0"), first.keys.at("t0"));
  EXPECT_NE(edited.keys.at("t1"), first.keys.at("t1"));

  // A result-affecting parameter changes every key; then nothing is left to do, unless forced.
  const Pipeline fixed = load_test_pipeline(registry, kSumPipeline);
  const auto [changed, changed_report] = run_planned(fixed, false);
  EXPECT_EQ(changed.to_run, ids);
  EXPECT_TRUE(changed_report.ok()) << changed_report.summary();
  EXPECT_TRUE(run_planned(fixed, false).first.to_run.empty());
  EXPECT_EQ(run_planned(fixed, true).first.to_run, ids);
}

TEST(Executor, StopOnErrorStartsNoNewTiles) {
  Registry registry;
  register_test_nodes(registry);
  std::string text = kSumPipeline;
  text.replace(text.find("{\"nodes\""), 1, R"({"on_error": "stop", "max_tiles_in_flight": 1, )");
  const Pipeline p = load_test_pipeline(registry, text, {R"(read.fail_tiles=["t2"])"});
  const RunReport report = run_test_pipeline(p, 8);
  EXPECT_TRUE(report.stopped_on_error);
  EXPECT_EQ(report.tiles[0].status, TileStatus::Done);
  EXPECT_EQ(report.tiles[1].status, TileStatus::Done);
  EXPECT_EQ(report.tiles[2].status, TileStatus::Failed);
  for (std::size_t i = 3; i < 8; ++i) EXPECT_EQ(report.tiles[i].status, TileStatus::NotRun) << i;
  EXPECT_THAT(report.summary(), HasSubstr("did not run to completion: t3 t4 t5 t6 t7"));
}

TEST(Executor, CancelStopsNewTilesAndRunningNodesSeeIt) {
  std::atomic<bool> cancel{false};
  std::atomic<bool> node_saw_cancel{false};
  Registry registry;
  add_hook_node(registry, "Work", "cancellable", kUnlimited, {"tile"}, {"value"}, [&](NodeContext& ctx) {
    if (ctx.tile_id() == "t1") {
      cancel = true;  // what the SIGINT handler does
      node_saw_cancel = ctx.cancelled();
      ctx.check_cancelled();
    }
  });
  add_hook_node(registry, "After", "plain", kUnlimited, {"value"}, {"value"}, [](NodeContext&) {});
  const Pipeline p = load_test_pipeline(registry, R"({"max_tiles_in_flight": 1, "nodes": {
    "work": {"type": "Work", "inputs": {"tile": "tile"}},
    "after": {"type": "After", "inputs": {"value": "work.value"}}}})");
  ExecutorOptions options;
  options.cancel = &cancel;
  const RunReport report = run_test_pipeline(p, 6, options);
  EXPECT_TRUE(node_saw_cancel.load());
  EXPECT_TRUE(report.cancelled);
  EXPECT_FALSE(report.ok());
  EXPECT_EQ(report.tiles[0].status, TileStatus::Done);
  EXPECT_EQ(report.tiles[1].status, TileStatus::Cancelled);
  EXPECT_EQ(report.tiles[1].nodes[1].status, NodeRunStatus::Skipped);
  for (std::size_t i = 2; i < 6; ++i) EXPECT_EQ(report.tiles[i].status, TileStatus::NotRun) << i;
  EXPECT_EQ(report.count(TileStatus::Failed), 0u);
}

TEST(Executor, SameResultsWithOneAndTwoThreads) {
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, kSumPipeline, {"read.fail_tiles=[\"t7\"]"});
  auto run_with = [&](int threads) {
    Collected out;
    const RunReport report = run_in_arena(threads, p, 40, out.options());
    nlohmann::json j = report.to_json();
    j.erase("seconds");
    j.erase("tile_phase");  // wall and CPU time, and the thread count itself
    for (auto& t : j["tiles"]) {
      t.erase("seconds");
      for (auto& n : t["nodes"]) n.erase("seconds");
    }
    for (auto& n : j["global_nodes"]) n.erase("seconds");
    return std::pair{out.texts, j};
  };
  const auto one = run_with(1);
  const auto two = run_with(2);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
  EXPECT_EQ(one.first.size(), 39u);
}

TEST(Executor, TilePhaseLoadCountsTheWorkersTheRunMayUse) {
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, kSumPipeline);
  for (const int threads : {1, 2}) {
    Collected out;
    const RunReport report = run_in_arena(threads, p, 20, out.options());
    ASSERT_TRUE(report.ok()) << report.summary();
    EXPECT_EQ(report.tile_phase.threads, threads);
    EXPECT_GT(report.tile_phase.wall_seconds, 0.0);
    EXPECT_LE(report.tile_phase.wall_seconds, report.seconds);
    const nlohmann::json j = report.to_json();
    ASSERT_TRUE(j.contains("tile_phase")) << j.dump();
    EXPECT_EQ(j["tile_phase"]["threads"], threads);
    EXPECT_DOUBLE_EQ(j["tile_phase"]["busy_fraction"].get<double>(), report.tile_phase.busy_fraction());
  }
}

TEST(Executor, LoadFailureFailsOnlyThatTile) {
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, kSumPipeline);
  TileSource tiles = numbered_tiles(3);
  auto load = tiles.load;
  tiles.load = [load](const std::string& id) {
    if (id == "t1") throw std::runtime_error("tile file t1.ply is truncated");
    return load(id);
  };
  Executor executor(p);
  const RunReport report = executor.run({{"scene", Packet::make(TestConfig{10})}}, tiles);
  EXPECT_EQ(report.tiles[1].status, TileStatus::Failed);
  EXPECT_EQ(report.tiles[1].failed_node, kTileSourceNode);
  EXPECT_THAT(report.tiles[1].error, HasSubstr("t1.ply is truncated"));
  EXPECT_EQ(report.count(TileStatus::Done), 2u);
}

TEST(Executor, GlobalNodeFailureFailsTheRunBeforeAnyTile) {
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, kSumPipeline);
  Executor executor(p);
  // No scene packet: a programming error of the caller, reported, not thrown.
  const RunReport report = executor.run({}, numbered_tiles(2));
  EXPECT_THAT(report.failure, HasSubstr("no packet for global source 'scene'"));
  EXPECT_EQ(report.count(TileStatus::NotRun), 2u);
  EXPECT_FALSE(report.ok());
}

TEST(Executor, NodeThatForgetsAnOutputFailsItsTile) {
  Registry registry;
  NodeDescriptor d;
  d.type = "Lazy";
  d.impl = "forgetful";
  d.inputs = {PortSpec::of<TestTile>("tile", "the tile")};
  d.outputs = {PortSpec::of<IntValue>("value", "never set")};
  struct Forgetful : Node {
    void process(NodeContext&) const override {}
  };
  d.create = [](const Params&) { return std::make_unique<Forgetful>(); };
  registry.add(std::move(d));
  const Pipeline p = load_test_pipeline(registry, R"({"nodes": {"lazy": {"type": "Lazy", "inputs": {"tile": "tile"}}}})");
  const RunReport report = run_test_pipeline(p, 1);
  EXPECT_EQ(report.tiles[0].status, TileStatus::Failed);
  EXPECT_THAT(report.tiles[0].error, HasSubstr("did not set its output 'value'"));
}

}  // namespace
}  // namespace utx::graph::test

namespace utx::graph::test {
namespace {

// An after-tiles node type: reads a global Int, records how many tiles had finished when it ran.
void add_after_tiles_node(Registry& registry, std::atomic<int>* tiles_done_when_run, std::atomic<int>* runs) {
  NodeDescriptor d;
  d.type = "Summary";
  d.impl = "count";
  d.default_impl = true;
  d.doc = "framework test node";
  d.scope = Scope::AfterTiles;
  d.inputs = {PortSpec::of<IntValue>("base", "a global value")};
  d.outputs = {PortSpec::of<IntValue>("summary", "the base, again")};
  struct Summary : Node {
    std::atomic<int>* seen;
    std::atomic<int>* runs;
    Summary(std::atomic<int>* s, std::atomic<int>* r) : seen(s), runs(r) {}
    void process(NodeContext& ctx) const override {
      runs->fetch_add(1);
      seen->store(seen->load() + 1000);  // marks that it ran; the tiles' count stays below
      ctx.out("summary", IntValue{ctx.in<IntValue>("base").value});
    }
  };
  d.create = [tiles_done_when_run, runs](const Params&) {
    return std::make_unique<Summary>(tiles_done_when_run, runs);
  };
  registry.add(std::move(d));
}

const char* kAfterTilesPipeline = R"({"nodes": {
  "base": {"type": "Base", "params": {"factor": 3}, "inputs": {"config": "scene"}},
  "unused_by_summary": {"type": "Base", "inputs": {"config": "scene"}},
  "read": {"type": "Read", "inputs": {"tile": "tile"}},
  "sum":  {"type": "Add", "inputs": {"a": "read.value", "b": "unused_by_summary.base"}},
  "summary": {"type": "Summary", "inputs": {"base": "base.base"}}
}})";

// A global node type that takes an Int and gives it on; while it runs it counts itself among the
// running ones and waits (a bounded spin) for `partners` others to be running, noting whether they came.
struct Overlap {
  std::atomic<int> running{0};
  std::mutex mutex;
  std::map<std::string, bool> met_partners;
  std::vector<std::string> started;
};
void add_overlap_node(Registry& registry, Overlap* overlap) {
  NodeDescriptor d;
  d.type = "Overlap";
  d.impl = "spin";
  d.default_impl = true;
  d.doc = "framework test node";
  d.scope = Scope::Global;
  d.inputs = {PortSpec::of<IntValue>("in", "a global value")};
  d.outputs = {PortSpec::of<IntValue>("out", "the value plus one")};
  d.params = {ParamSpec::integer("partners", 0, 0, 10, "other nodes to wait for")};
  struct OverlapNode : Node {
    Overlap* overlap;
    int partners;
    OverlapNode(Overlap* o, int n) : overlap(o), partners(n) {}
    void process(NodeContext& ctx) const override {
      {
        std::lock_guard lock(overlap->mutex);
        overlap->started.push_back(ctx.node_name());
      }
      overlap->running.fetch_add(1);
      // Bounded by time, not by yields: run one after the other, each waits the full bound.
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      spin_until([&] { return overlap->running.load() >= partners + 1 || std::chrono::steady_clock::now() > give_up; });
      const bool met = overlap->running.load() >= partners + 1;
      {
        std::lock_guard lock(overlap->mutex);
        overlap->met_partners[ctx.node_name()] = met;
      }
      // Leaves only once every partner has seen it running.
      spin_until([&] {
        std::lock_guard lock(overlap->mutex);
        return overlap->met_partners.size() >= static_cast<std::size_t>(partners + 1) ||
               std::chrono::steady_clock::now() > give_up;
      });
      overlap->running.fetch_sub(1);
      ctx.out("out", IntValue{ctx.in<IntValue>("in").value + 1});
    }
  };
  d.create = [overlap](const Params& p) {
    return std::make_unique<OverlapNode>(overlap, static_cast<int>(p.get_int("partners")));
  };
  registry.add(std::move(d));
}

// Globals that do not depend on each other run at the same time; one that reads another's output
// starts after it, sees its value, and the report lists the runs wave by wave.
TEST(Executor, IndependentGlobalNodesRunTogetherAndDependentOnesAfterThem) {
  Registry registry;
  register_test_nodes(registry);
  Overlap overlap;
  add_overlap_node(registry, &overlap);
  const Pipeline p = load_test_pipeline(registry, R"({"nodes": {
    "base": {"type": "Base", "params": {"factor": 3}, "inputs": {"config": "scene"}},
    "first": {"type": "Overlap", "params": {"partners": 1}, "inputs": {"in": "base.base"}},
    "after_first": {"type": "Overlap", "inputs": {"in": "first.out"}},
    "second": {"type": "Overlap", "params": {"partners": 1}, "inputs": {"in": "base.base"}},
    "read": {"type": "Read", "inputs": {"tile": "tile"}},
    "sum":  {"type": "Add", "inputs": {"a": "read.value", "b": "after_first.out", "c": "second.out"}}
  }})");
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  tbb::task_arena arena(2);
  RunReport report;
  Executor executor(p);
  arena.execute([&] { report = executor.run({{"scene", Packet::make(TestConfig{10})}}, numbered_tiles(1)); });
  ASSERT_TRUE(report.ok()) << report.summary();
  EXPECT_TRUE(overlap.met_partners.at("first")) << "first ran alone";
  EXPECT_TRUE(overlap.met_partners.at("second")) << "second ran alone";
  EXPECT_EQ(overlap.started.back(), "after_first");
  std::vector<std::string> reported;
  for (const auto& n : report.global_nodes) reported.push_back(n.node);
  EXPECT_EQ(reported, (std::vector<std::string>{"base", "first", "second", "after_first"}));
  EXPECT_EQ(executor.global_outputs().at("after_first.out").get<IntValue>().value,
            executor.global_outputs().at("first.out").get<IntValue>().value + 1);
}

TEST(Executor, AfterTilesNodeRunsOnceWhenEveryTileHasFinished) {
  Registry registry;
  register_test_nodes(registry);
  std::atomic<int> marks{0}, runs{0};
  add_after_tiles_node(registry, &marks, &runs);
  const Pipeline p = load_test_pipeline(registry, kAfterTilesPipeline);
  ExecutorOptions options;
  std::atomic<int> tiles_after_summary{0};
  options.on_tile_done = [&](const TileOutcome&) {
    if (marks.load() >= 1000) tiles_after_summary.fetch_add(1);
    marks.fetch_add(1);
  };
  Executor executor(p);
  const RunReport report = executor.run({{"scene", Packet::make(TestConfig{10})}}, numbered_tiles(6), options);
  ASSERT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(runs.load(), 1);
  EXPECT_EQ(tiles_after_summary.load(), 0);
  EXPECT_EQ(marks.load(), 1006);
  ASSERT_EQ(report.global_nodes.size(), 3u);
  EXPECT_EQ(report.global_nodes.back().node, "summary");
  EXPECT_EQ(executor.global_outputs().at("summary.summary").get<IntValue>().value, 30);
}

TEST(Executor, WithoutTilesOnlyTheGlobalsAnAfterTilesNodeNeedsRun) {
  Registry registry;
  register_test_nodes(registry);
  std::atomic<int> marks{0}, runs{0};
  add_after_tiles_node(registry, &marks, &runs);
  const Pipeline p = load_test_pipeline(registry, kAfterTilesPipeline);
  Executor executor(p);
  const RunReport report = executor.run({{"scene", Packet::make(TestConfig{10})}}, numbered_tiles(0));
  ASSERT_TRUE(report.failure.empty()) << report.failure;
  EXPECT_EQ(runs.load(), 1);
  std::vector<std::string> ran;
  for (const auto& n : report.global_nodes) ran.push_back(n.node);
  EXPECT_EQ(ran, (std::vector<std::string>{"base", "summary"}));
}

TEST(Executor, AfterTilesNodeDoesNotRunAfterAStopOnError) {
  Registry registry;
  register_test_nodes(registry);
  std::atomic<int> marks{0}, runs{0};
  add_after_tiles_node(registry, &marks, &runs);
  const Pipeline p = load_test_pipeline(registry, R"({"on_error": "stop", "nodes": {
    "base": {"type": "Base", "inputs": {"config": "scene"}},
    "read": {"type": "Read", "params": {"fail_tiles": ["t0"]}, "inputs": {"tile": "tile"}},
    "summary": {"type": "Summary", "inputs": {"base": "base.base"}}}})");
  Executor executor(p);
  ExecutorOptions options;
  options.max_tiles_in_flight = 1;
  const RunReport report = executor.run({{"scene", Packet::make(TestConfig{1})}}, numbered_tiles(3), options);
  EXPECT_TRUE(report.stopped_on_error);
  EXPECT_EQ(runs.load(), 0);
}

TEST(AfterTilesValidation, OutputsAndInputsKeepToTheirScope) {
  Registry registry;
  register_test_nodes(registry);
  std::atomic<int> marks{0}, runs{0};
  add_after_tiles_node(registry, &marks, &runs);
  const Diagnostics fed_by_tile = validation_problems(registry, R"({"nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tile"}},
    "summary": {"type": "Summary", "inputs": {"base": "read.value"}}}})");
  EXPECT_THAT(fed_by_tile.format("p.json"), HasSubstr("after-tiles node 'summary' is fed by the per-tile 'read.value'"));
  const Diagnostics feeds_a_tile = validation_problems(registry, R"({"nodes": {
    "base": {"type": "Base", "inputs": {"config": "scene"}},
    "summary": {"type": "Summary", "inputs": {"base": "base.base"}},
    "read": {"type": "Read", "inputs": {"tile": "tile"}},
    "sum": {"type": "Add", "inputs": {"a": "read.value", "b": "summary.summary"}}}})");
  EXPECT_THAT(feeds_a_tile.format("p.json"), HasSubstr("node 'sum' is fed by 'summary.summary', which runs after the tiles"));
}


// --- the tile hand-out of a distributed run (TileSource::next) -----------------------------------

TEST(Executor, NextTileIsAskedOnlyWhenATileCanStart) {
  constexpr int kLimit = 2;
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, R"({"max_tiles_in_flight": 2, "nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tile"}}}})");
  TileSource tiles = numbered_tiles(7);
  std::mutex mutex;
  int given = 0, finished = 0, most_unfinished_when_asked = 0;
  std::vector<std::size_t> handed;
  // Backwards, so that the order is visibly the hand-out's and not the list's.
  tiles.next = [&]() -> std::optional<std::size_t> {
    std::lock_guard lock(mutex);
    most_unfinished_when_asked = std::max(most_unfinished_when_asked, given - finished);
    if (given == 7) return std::nullopt;
    handed.push_back(static_cast<std::size_t>(6 - given));
    return 6 - given++;
  };
  ExecutorOptions options;
  std::vector<std::string> done_order;
  options.on_tile_done = [&](const TileOutcome& t) {
    std::lock_guard lock(mutex);
    ++finished;
    done_order.push_back(t.report.tile);
  };
  Executor executor(p);
  const RunReport report = executor.run({{"scene", Packet::make(TestConfig{1})}}, tiles, options);
  ASSERT_TRUE(report.ok()) << report.summary();
  // Asked with a free slot only: never while kLimit tiles it was given are unfinished.
  EXPECT_LT(most_unfinished_when_asked, kLimit);
  EXPECT_EQ(handed, (std::vector<std::size_t>{6, 5, 4, 3, 2, 1, 0}));
  ASSERT_EQ(report.tiles.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(report.tiles[i].tile, tiles.tile_ids[i]) << "reports stay in list order";
}

TEST(Executor, TilesTheHandOutNeverGivesAreNotRun) {
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, kSumPipeline);
  TileSource tiles = numbered_tiles(5);
  std::atomic<int> calls{0};
  tiles.next = [&]() -> std::optional<std::size_t> {
    const int n = calls++;
    if (n < 2) return static_cast<std::size_t>(2 * n + 1);  // tiles 1 and 3 only: another rank has the rest
    return std::nullopt;
  };
  Collected out;
  Executor executor(p);
  const RunReport report = executor.run({{"scene", Packet::make(TestConfig{10})}}, tiles, out.options());
  EXPECT_EQ(report.count(TileStatus::Done), 2u);
  EXPECT_EQ(report.count(TileStatus::NotRun), 3u);
  EXPECT_EQ(report.tiles[1].status, TileStatus::Done);
  EXPECT_EQ(report.tiles[3].status, TileStatus::Done);
  EXPECT_EQ(out.texts.size(), 2u);
  EXPECT_TRUE(report.failure.empty()) << report.failure;
}

TEST(Executor, HandOutGivingAnUnknownTileFailsTheRun) {
  Registry registry;
  register_test_nodes(registry);
  const Pipeline p = load_test_pipeline(registry, kSumPipeline);
  TileSource tiles = numbered_tiles(2);
  tiles.next = []() -> std::optional<std::size_t> { return 9; };
  Executor executor(p);
  const RunReport report = executor.run({{"scene", Packet::make(TestConfig{10})}}, tiles, {});
  EXPECT_THAT(report.failure, HasSubstr("the tile hand-out failed: TileSource::next gave tile 9 of 2"));
  EXPECT_FALSE(report.ok());
}

TEST(Executor, AfterTilePhaseRunsBeforeTheAfterTilesNodesAndTheyCanBeLeftToAnotherRank) {
  for (const bool run_after_tiles : {true, false}) {
    Registry registry;
    register_test_nodes(registry);
    std::atomic<int> marks{0}, runs{0};
    add_after_tiles_node(registry, &marks, &runs);
    const Pipeline p = load_test_pipeline(registry, kAfterTilesPipeline);
    ExecutorOptions options;
    int runs_when_phase_ended = -1;
    options.after_tile_phase = [&] { runs_when_phase_ended = runs.load(); };
    options.run_after_tiles_nodes = run_after_tiles;
    Executor executor(p);
    const RunReport report = executor.run({{"scene", Packet::make(TestConfig{10})}}, numbered_tiles(3), options);
    ASSERT_TRUE(report.ok()) << report.summary();
    EXPECT_EQ(runs_when_phase_ended, 0);
    EXPECT_EQ(runs.load(), run_after_tiles ? 1 : 0);
  }
}

TEST(Executor, NodesSeeTheWorkShareOfTheRun) {
  struct TwoRanks : WorkShare {
    int rank() const override { return 1; }
    int ranks() const override { return 2; }
  } share;
  Registry registry;
  std::atomic<int> seen_rank{-1}, seen_ranks{-1};
  add_hook_node(registry, "Probe", "share", kUnlimited, {"tile"}, {"value"}, [&](NodeContext& ctx) {
    seen_rank = ctx.share().rank();
    seen_ranks = ctx.share().ranks();
  });
  const Pipeline p = load_test_pipeline(registry, R"({"nodes": {"probe": {"type": "Probe", "inputs": {"tile": "tile"}}}})");
  ExecutorOptions options;
  options.share = &share;
  const RunReport report = run_test_pipeline(p, 1, options);
  ASSERT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(seen_rank.load(), 1);
  EXPECT_EQ(seen_ranks.load(), 2);
  EXPECT_EQ(report.tiles[0].rank, 1);
}

// A node keeps products across runs under ctx.cache_key(): the run's key of that node, and the
// same key when NodeHarness runs it with its inputs from sources of the ports' names.
TEST(Executor, NodesSeeTheirCacheKeyInARunAndInTheHarness) {
  Registry registry;
  std::mutex mutex;
  std::map<std::string, std::uint64_t> seen;
  add_hook_node(registry, "Probe", "key", kUnlimited, {"tile"}, {"value"}, [&](NodeContext& ctx) {
    std::lock_guard lock(mutex);
    seen[ctx.node_name()] = ctx.cache_key();
    ctx.out("value", IntValue{1});
  });
  add_hook_node(registry, "After", "key", kUnlimited, {"value"}, {"sum"}, [&](NodeContext& ctx) {
    std::lock_guard lock(mutex);
    seen[ctx.node_name()] = ctx.cache_key();
    ctx.out("sum", IntValue{2});
  });
  const Pipeline p = load_test_pipeline(registry, R"({"nodes": {
      "probe": {"type": "Probe", "inputs": {"tile": "tile"}},
      "after": {"type": "After", "inputs": {"value": "probe.value"}}}})");
  const RunReport report = run_test_pipeline(p, 2);
  ASSERT_TRUE(report.ok()) << report.summary();
  const auto keys = node_cache_keys(p);
  EXPECT_EQ(seen.at("probe"), keys.at("probe"));
  EXPECT_EQ(seen.at("after"), keys.at("after"));
  EXPECT_NE(keys.at("probe"), keys.at("after"));

  NodeHarness harness(registry, "Probe");
  harness.input("tile", TestTile{"t0", 1}).run();
  EXPECT_EQ(seen.at("Probe"), keys.at("probe"));
}

}  // namespace
}  // namespace utx::graph::test
