// Every built-in node type is one contract, and every parameter a built-in declares is read.
#include <gtest/gtest.h>

#include <map>

#include "graph/registry.h"
#include "nodes/builtin.h"

namespace utx::nodes {
namespace {

graph::Registry builtin_registry() {
  graph::Registry registry;
  register_builtin_nodes(registry);
  return registry;
}

nlohmann::json defaults_of(const graph::NodeDescriptor& d) {
  nlohmann::json values = nlohmann::json::object();
  for (const auto& p : d.params) values[p.name] = p.default_value;
  return values;
}

TEST(BuiltinNodes, EveryDeclaredParameterIsReadWhenTheNodeIsCreated) {
  const graph::Registry registry = builtin_registry();
  ASSERT_FALSE(registry.all().empty());
  for (const auto& d : registry.all()) {
    graph::ParamReadLog log;
    const graph::Params params(defaults_of(d), &log);
    ASSERT_NE(d.create(params), nullptr) << d.type << "/" << d.impl;
    for (const auto& p : d.params)
      EXPECT_TRUE(log.names.contains(p.name)) << d.type << "/" << d.impl << " declares '" << p.name
                                              << "' but never reads it";
  }
}

TEST(BuiltinNodes, EveryTypeIsRegisteredAsAContractWithADoc) {
  const graph::Registry registry = builtin_registry();
  for (const auto& name : registry.types()) {
    const graph::NodeType* type = registry.type(name);
    ASSERT_NE(type, nullptr) << name;
    EXPECT_FALSE(type->doc.empty()) << name;
    EXPECT_FALSE(type->outputs.empty()) << name;
  }
}

// A parameter that several nodes take is declared once: the same doc, default and range everywhere.
TEST(BuiltinNodes, AParameterTakenBySeveralImplementationsIsDeclaredOnce) {
  const graph::Registry registry = builtin_registry();
  auto same = [](const graph::ParamSpec& a, const graph::ParamSpec& b) {
    return a.kind == b.kind && a.default_value == b.default_value && a.min == b.min && a.max == b.max &&
           a.choices == b.choices && a.doc == b.doc && a.affects_result == b.affects_result;
  };
  for (const auto& type : registry.types()) {
    std::map<std::string, const graph::ParamSpec*> seen;
    for (const auto* d : registry.impls(type))
      for (const auto& p : d->params) {
        auto [it, first] = seen.emplace(p.name, &p);
        EXPECT_TRUE(first || same(*it->second, p)) << type << "/" << d->impl << ": '" << p.name
                                                   << "' differs from another implementation's";
      }
  }
  const auto* refine = registry.find("RayRefine");
  const auto* rays = registry.find("CoarseVisibility", "rays_only");
  ASSERT_NE(refine, nullptr);
  ASSERT_NE(rays, nullptr);
  auto skip = [](const graph::NodeDescriptor& d) {
    for (const auto& p : d.params)
      if (p.name == "index_skip_voxels") return &p;
    return static_cast<const graph::ParamSpec*>(nullptr);
  };
  ASSERT_NE(skip(*refine), nullptr);
  ASSERT_NE(skip(*rays), nullptr);
  EXPECT_TRUE(same(*skip(*refine), *skip(*rays)));
}

// Swapping CoarseVisibility's impl needs no rewiring: all three take the same ports.
TEST(BuiltinNodes, CoarseVisibilityImplementationsShareTheirPorts) {
  const graph::Registry registry = builtin_registry();
  std::vector<std::string> first;
  for (const auto* d : registry.impls("CoarseVisibility")) {
    std::vector<std::string> ports;
    for (const auto& p : d->inputs) ports.push_back(p.name + ":" + p.type);
    if (first.empty()) first = ports;
    EXPECT_EQ(ports, first) << d->impl;
  }
  EXPECT_EQ(first, (std::vector<std::string>{"scene:Scene", "tile:Tile", "depth:DepthMaps", "index:SceneIndex"}));
  EXPECT_FALSE(registry.find("CoarseVisibility", "depth_map")->inputs[2].optional);
  EXPECT_TRUE(registry.find("CoarseVisibility", "tile_local")->inputs[2].optional);
  EXPECT_TRUE(registry.find("CoarseVisibility", "tile_local")->inputs[3].optional);
  EXPECT_FALSE(registry.find("CoarseVisibility", "rays_only")->inputs[3].optional);
}

}  // namespace
}  // namespace utx::nodes
