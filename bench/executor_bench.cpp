// The executor's own overhead: no-op nodes in a chain, so all time is scheduling, joins, the
// limiter and bookkeeping. Reported per tile and per node-tile in microseconds.
//   build/<dir>/bin/utexgen_executor_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "graph/executor.h"
#include "graph/pipeline.h"

namespace {

using namespace utx::graph;

struct Token {
  int value = 0;
};

}  // namespace

UTX_PORT_TYPE(Token, "Token");

namespace {

class NoOp final : public Node {
 public:
  void process(NodeContext& ctx) const override { ctx.out("out", Token{1}); }
};

Registry make_registry() {
  Registry registry;
  NodeDescriptor first;
  first.type = "First";
  first.impl = "noop";
  first.inputs = {PortSpec::of<Token>("tile", "tile token")};
  first.outputs = {PortSpec::of<Token>("out", "token")};
  first.create = [](const Params&) { return std::make_unique<NoOp>(); };
  registry.add(first);
  NodeDescriptor next = first;
  next.type = "Next";
  next.inputs = {PortSpec::of<Token>("in", "token")};
  registry.add(next);
  NodeDescriptor join = first;
  join.type = "Join";
  join.inputs = {PortSpec::of<Token>("a", "token"), PortSpec::of<Token>("b", "token")};
  registry.add(join);
  return registry;
}

// A chain of `nodes` no-op nodes; with `fan_in`, the last node joins the first and the previous.
std::string chain_pipeline(int nodes, bool fan_in) {
  std::string text = R"({"max_tiles_in_flight": 4, "nodes": {"n0": {"type": "First", "inputs": {"tile": "tile"}})";
  for (int i = 1; i < nodes; ++i) {
    const std::string prev = "n" + std::to_string(i - 1) + ".out";
    if (fan_in && i == nodes - 1)
      text += ", \"n" + std::to_string(i) + R"(": {"type": "Join", "inputs": {"a": "n0.out", "b": ")" + prev + "\"}}";
    else
      text += ", \"n" + std::to_string(i) + R"(": {"type": "Next", "inputs": {"in": ")" + prev + "\"}}";
  }
  return text + "}}";
}

void run_chain(benchmark::State& state, bool fan_in) {
  const int nodes = static_cast<int>(state.range(0));
  const int tiles = static_cast<int>(state.range(1));
  Registry registry = make_registry();
  Diagnostics diagnostics;
  PipelineDocument doc = parse_pipeline_text(chain_pipeline(nodes, fan_in), ".", diagnostics);
  auto pipeline = validate_pipeline(doc, registry, {{"tile", "Token", Scope::PerTile}}, {}, diagnostics);
  if (!pipeline) {
    state.SkipWithError(diagnostics.format("bench").c_str());
    return;
  }
  TileSource source;
  for (int i = 0; i < tiles; ++i) source.tile_ids.push_back("t" + std::to_string(i));
  const Packet token = Packet::make(Token{0});
  source.load = [token](const std::string&) { return std::map<std::string, Packet>{{"tile", token}}; };
  Executor executor(*pipeline);
  double seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    RunReport report = executor.run({}, source);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!report.ok()) state.SkipWithError(report.summary().c_str());
    benchmark::DoNotOptimize(report);
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["us_per_tile"] = 1e6 * seconds / (runs * tiles);
  state.counters["us_per_node_tile"] = 1e6 * seconds / (runs * tiles * nodes);
}

void BM_ExecutorChain(benchmark::State& state) { run_chain(state, false); }
void BM_ExecutorFanIn(benchmark::State& state) { run_chain(state, true); }

}  // namespace

// Args: nodes in the chain, tiles per run.
BENCHMARK(BM_ExecutorChain)->Args({1, 256})->Args({8, 256})->Args({8, 1024})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExecutorFanIn)->Args({8, 256})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
