// The pipelines shipped in pipelines/ against the built-in nodes: every node of the default method
// takes every implementation of its type with no other edit, and ci.json is the default method
// but for what it says.
#include <gtest/gtest.h>

#include <filesystem>

#include "graph/pipeline_load.h"
#include "nodes/builtin.h"
#include "nodes/common/run_sources.h"

namespace utx::nodes {
namespace {

const std::filesystem::path kPipelines = std::filesystem::path(UTEXGEN_SOURCE_DIR) / "pipelines";

// The pipeline's descriptors point into `registry`, which must outlive it.
std::optional<graph::Pipeline> load(graph::Registry& registry, const std::string& file,
                                    const std::vector<std::string>& overrides, graph::Diagnostics& diagnostics) {
  graph::PluginLoader plugins;
  return graph::load_pipeline(kPipelines / file, registry, plugins, texturing_run_sources(), overrides, diagnostics);
}

TEST(ShippedPipelines, EveryNodeOfTheDefaultMethodTakesEveryImplementationOfItsType) {
  graph::Registry registry;
  register_builtin_nodes(registry);
  graph::Diagnostics problems;
  const auto shipped = load(registry, "utexgen.json", {}, problems);
  ASSERT_TRUE(shipped) << problems.format("utexgen.json");
  int swaps = 0;
  for (const auto& node : shipped->nodes) {
    for (const graph::NodeDescriptor* impl : registry.impls(node.descriptor->type)) {
      graph::Diagnostics d;
      const auto swapped = load(registry, "utexgen.json", {node.name + ".impl=" + impl->impl}, d);
      ASSERT_TRUE(swapped) << node.name << ".impl=" << impl->impl << ":\n" << d.format("utexgen.json");
      EXPECT_EQ(swapped->find(node.name)->descriptor->impl, impl->impl);
      ++swaps;
    }
  }
  EXPECT_GT(swaps, static_cast<int>(shipped->nodes.size()));  // some type has more than one impl
}

TEST(ShippedPipelines, CiIsTheDefaultMethodWithSmallerPages) {
  graph::Registry registry;
  register_builtin_nodes(registry);
  graph::Diagnostics d;
  const auto ci = load(registry, "ci.json", {}, d);
  const auto shipped = load(registry, "utexgen.json", {"bake.max_page_size=2048"}, d);
  ASSERT_TRUE(ci && shipped) << d.format("pipelines");
  ASSERT_EQ(ci->nodes.size(), shipped->nodes.size());
  for (std::size_t i = 0; i < ci->nodes.size(); ++i) {
    const auto& a = ci->nodes[i];
    const auto& b = shipped->nodes[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.descriptor, b.descriptor) << a.name;
    EXPECT_EQ(a.params.json(), b.params.json()) << a.name;
    ASSERT_EQ(a.inputs.size(), b.inputs.size()) << a.name;
    for (const auto& [port, connection] : a.inputs) EXPECT_EQ(connection.text(), b.inputs.at(port).text());
  }
  EXPECT_EQ(ci->on_error, shipped->on_error);
  EXPECT_EQ(ci->max_tiles_in_flight, shipped->max_tiles_in_flight);
}

}  // namespace
}  // namespace utx::nodes
