// Parsing and validating generated pipelines of 1k, 10k and 100k nodes (and one too deeply nested
// file): the time per node must stay flat as the pipeline grows. Shapes:
//   valid   - a chain of Add nodes, each fed by the one before and by a global node;
//   missing - every node connected to a node that does not exist (each error looks for a
//             "did you mean" among all node names);
//   unknown - every node given a parameter it does not declare.
//   build/<dir>/bin/utexgen_pipeline_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "graph/pipeline.h"
#include "graph/testing/test_nodes.h"

namespace {

using namespace utx::graph;

enum class Shape { Valid, Missing, Unknown };

std::string generated_pipeline(std::size_t nodes, Shape shape) {
  std::string text = R"({"name": "generated", "nodes": {
  "base": {"type": "Base", "inputs": {"config": "scene"}},
  "read": {"type": "Read", "inputs": {"tile": "tile"}})";
  for (std::size_t i = 0; i < nodes; ++i) {
    const std::string previous = i == 0 ? "read.value" : "n" + std::to_string(i - 1) + ".sum";
    const std::string a = shape == Shape::Missing ? "m" + std::to_string(i) + ".sum" : previous;
    text += ",\n  \"n" + std::to_string(i) + R"(": {"type": "Add", )";
    if (shape == Shape::Unknown) text += R"("params": {"factr": 2}, )";
    text += R"("inputs": {"a": ")" + a + R"(", "b": "base.base"}})";
  }
  return text + "\n}}\n";
}

void validate(benchmark::State& state, Shape shape) {
  Registry registry;
  test::register_test_nodes(registry);
  const RunSources sources = test::test_sources();
  const std::size_t nodes = static_cast<std::size_t>(state.range(0));
  const std::string text = generated_pipeline(nodes, shape);
  std::size_t problems = 0;
  for (auto _ : state) {
    Diagnostics diagnostics;
    const PipelineDocument doc = parse_pipeline_text(text, ".", diagnostics);
    const auto pipeline = validate_pipeline(doc, registry, sources, {}, diagnostics);
    benchmark::DoNotOptimize(pipeline);
    problems = diagnostics.size();
  }
  state.counters["problems"] = static_cast<double>(problems);
  state.counters["file_MB"] = static_cast<double>(text.size()) / 1e6;
  // Seconds per node, printed with an SI prefix ("2.1u" is 2.1 microseconds).
  state.counters["per_node"] = benchmark::Counter(static_cast<double>(nodes),
                                                  benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ValidChain(benchmark::State& state) { validate(state, Shape::Valid); }
void BM_MissingConnections(benchmark::State& state) { validate(state, Shape::Missing); }
void BM_UnknownParameters(benchmark::State& state) { validate(state, Shape::Unknown); }

// The 200 KB file of nested arrays that once cost 10 GB: rejected by the nesting bound.
void BM_NestedArrays(benchmark::State& state) {
  const std::size_t depth = static_cast<std::size_t>(state.range(0));
  const std::string text = R"({"nodes": {}, "doc": )" + std::string(depth, '[') + std::string(depth, ']') + "}";
  for (auto _ : state) {
    Diagnostics diagnostics;
    benchmark::DoNotOptimize(parse_pipeline_text(text, ".", diagnostics));
  }
}

}  // namespace

BENCHMARK(BM_ValidChain)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MissingConnections)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UnknownParameters)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NestedArrays)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
