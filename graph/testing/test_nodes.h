#pragma once
// Framework test node types: small packets and nodes, registered by the tests only, plus helpers
// to load and run a pipeline of them.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "graph/executor.h"
#include "graph/pipeline.h"
#include "graph/plugin_loader.h"
#include "graph/registry.h"

namespace utx::graph::test {

struct TestConfig {
  std::int64_t base = 0;
};
struct TestTile {
  std::string id;
  std::int64_t value = 0;
};
struct IntValue {
  std::int64_t value = 0;
};
struct TextValue {
  std::string text;
};

}  // namespace utx::graph::test

UTX_PORT_TYPE(utx::graph::test::TestConfig, "Scene");
UTX_PORT_TYPE(utx::graph::test::TestTile, "Tile");
UTX_PORT_TYPE(utx::graph::test::IntValue, "Int");
UTX_PORT_TYPE(utx::graph::test::TextValue, "Text");

namespace utx::graph::test {

// The utexgen app's run sources, "scene" (Scene, global) and "tile" (Tile, per tile): the test
// packets carry those type names so test pipelines also validate with the utexgen binary.
RunSources test_sources();

// Base (global): config -> base = config.base * factor.
// Read: tile -> value = (tile.value * scale + offset), negated in mode "negate"; throws for the
//   tiles in fail_tiles.
// Add: a, b (+ optional c) -> sum.
// Describe: value -> text.
void register_test_nodes(Registry& registry);

// A node type whose process() calls `hook`, for tests that need to observe or steer execution.
// Ports are all "Int" ("value" unless named otherwise); `inputs` may include "tile" (Tile).
using Hook = std::function<void(NodeContext&)>;
void add_hook_node(Registry& registry, const std::string& type, const std::string& impl, int concurrency,
                   std::vector<std::string> inputs, std::vector<std::string> outputs, Hook hook);

// Validates or throws ValidationError.
Pipeline load_test_pipeline(Registry& registry, const std::string& json_text,
                            const std::vector<std::string>& overrides = {});

// Validation problems of a pipeline text (empty when valid).
Diagnostics validation_problems(Registry& registry, const std::string& json_text,
                                const std::vector<std::string>& overrides = {});

// Tiles "t0".."t<n-1>" whose TestTile::value is index + 1.
TileSource numbered_tiles(std::size_t n);

// Runs with scene.base = 10.
RunReport run_test_pipeline(const Pipeline& pipeline, std::size_t tiles, const ExecutorOptions& options = {});

}  // namespace utx::graph::test
