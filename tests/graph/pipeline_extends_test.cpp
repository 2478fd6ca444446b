// A pipeline that extends another says only what differs; `--set NODE.impl=NAME` swaps an
// implementation, and the parameters written for another implementation of the type do not stop it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "graph/pipeline_load.h"
#include "graph/testing/test_nodes.h"

namespace utx::graph::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const char* kBase = R"({"name": "base", "max_tiles_in_flight": 3, "nodes": {
  "text": {"type": "Describe", "inputs": {"value": "sum.sum"}},
  "sum":  {"type": "Add", "inputs": {"a": "read.value", "b": "base.base", "c": "read.value"}},
  "read": {"type": "Read", "params": {"offset": 3, "scale": 2.0, "mode": "negate"}, "inputs": {"tile": "tile"}},
  "base": {"type": "Base", "impl": "times", "params": {"factor": 5}, "inputs": {"config": "scene"}}
}})";

class PipelineExtends : public ::testing::Test {
 protected:
  void SetUp() override {
    register_test_nodes(registry);
    dir = fs::temp_directory_path() / ("utexgen_pipeline_extends_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir / "sub");
    write("base.json", kBase);
  }
  void TearDown() override { fs::remove_all(dir); }

  void write(const std::string& name, const std::string& text) const {
    std::ofstream out(dir / name, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good());
  }

  std::optional<Pipeline> load(const std::string& name, Diagnostics& diagnostics,
                               const std::vector<std::string>& overrides = {}) {
    PluginLoader plugins;
    return load_pipeline(dir / name, registry, plugins, test_sources(), overrides, diagnostics);
  }

  Pipeline load_valid(const std::string& name, const std::vector<std::string>& overrides = {}) {
    Diagnostics diagnostics;
    auto pipeline = load(name, diagnostics, overrides);
    if (!pipeline) throw ValidationError(name, diagnostics);
    return std::move(*pipeline);
  }

  Registry registry;
  fs::path dir;
};

TEST_F(PipelineExtends, OverridesOneParameterAndKeepsEverythingElseOfTheBase) {
  write("derived.json", R"({"extends": "base.json", "name": "derived",
                            "nodes": {"read": {"params": {"offset": 7}}}})");
  const Pipeline p = load_valid("derived.json");
  EXPECT_EQ(p.name, "derived");
  EXPECT_EQ(p.max_tiles_in_flight, 3);
  ASSERT_EQ(p.nodes.size(), 4u);
  const PipelineNode* read = p.find("read");
  EXPECT_EQ(read->params.get_int("offset"), 7);
  EXPECT_EQ(read->params.get_float("scale"), 2.0);
  EXPECT_EQ(read->params.get_string("mode"), "negate");
  EXPECT_EQ(p.find("base")->params.get_int("factor"), 5);
  EXPECT_EQ(p.find("sum")->inputs.at("b").text(), "base.base");
}

TEST_F(PipelineExtends, NullRemovesAParameterAPortOrANode) {
  write("derived.json", R"({"extends": "base.json", "nodes": {
    "read": {"params": {"scale": null}},
    "sum":  {"inputs": {"c": null}},
    "text": null}})");
  const Pipeline p = load_valid("derived.json");
  EXPECT_EQ(p.find("read")->params.get_float("scale"), 1.0);  // the declared default again
  EXPECT_EQ(p.find("read")->params.get_int("offset"), 3);
  EXPECT_FALSE(p.find("sum")->inputs.contains("c"));
  EXPECT_EQ(p.find("text"), nullptr);
  EXPECT_EQ(p.nodes.size(), 3u);
}

TEST_F(PipelineExtends, ANodeOfAnotherTypeReplacesTheBasesWhole) {
  // The base's "read" has Read's parameters; merged into a Describe they would all be unknown.
  write("derived.json", R"({"extends": "base.json", "nodes": {
    "read": {"type": "Describe", "inputs": {"value": "base.base"}},
    "sum":  {"inputs": {"a": "base.base", "c": null}},
    "text": null}})");
  const Pipeline p = load_valid("derived.json");
  EXPECT_EQ(p.find("read")->descriptor->type, "Describe");
  EXPECT_EQ(p.find("read")->inputs.size(), 1u);
}

TEST_F(PipelineExtends, ChainsResolveRelativeToEachFile) {
  write("sub/middle.json", R"({"extends": "../base.json", "nodes": {"base": {"params": {"factor": 9}}}})");
  write("top.json", R"({"extends": "sub/middle.json", "nodes": {"read": {"params": {"mode": "plain"}}}})");
  const Pipeline p = load_valid("top.json");
  EXPECT_EQ(p.find("base")->params.get_int("factor"), 9);
  EXPECT_EQ(p.find("read")->params.get_string("mode"), "plain");
  EXPECT_EQ(p.find("read")->params.get_int("offset"), 3);
}

TEST_F(PipelineExtends, AProblemOfTheBaseIsReportedAtExtendsNamingTheBase) {
  write("broken.json", R"({"nodes": {"read": {"type": "Read",, }}})");
  write("derived.json", R"({"extends": "broken.json", "nodes": {}})");
  Diagnostics d;
  EXPECT_FALSE(load("derived.json", d).has_value());
  ASSERT_EQ(d.size(), 1u) << d.format("derived.json");
  EXPECT_EQ(d.items()[0].location, "/extends");
  EXPECT_EQ(d.items()[0].kind, DiagnosticKind::Syntax);
  EXPECT_THAT(d.items()[0].message, HasSubstr((dir / "broken.json").string()));
  EXPECT_THAT(d.items()[0].message, HasSubstr("line 1, column"));
}

TEST_F(PipelineExtends, AMissingBaseIsAnErrorNotAnEmptyPipeline) {
  write("derived.json", R"({"extends": "nowhere.json", "nodes": {}})");
  Diagnostics d;
  EXPECT_FALSE(load("derived.json", d).has_value());
  ASSERT_EQ(d.size(), 1u) << d.format("derived.json");
  EXPECT_EQ(d.items()[0].kind, DiagnosticKind::Io);
  EXPECT_THAT(d.items()[0].message, HasSubstr("nowhere.json"));
  EXPECT_THAT(d.items()[0].message, HasSubstr("cannot read the file"));
}

TEST_F(PipelineExtends, FilesThatExtendEachOtherAreACycleNotAHang) {
  write("a.json", R"({"extends": "b.json", "nodes": {}})");
  write("b.json", R"({"extends": "a.json", "nodes": {}})");
  Diagnostics d;
  EXPECT_FALSE(load("a.json", d).has_value());
  ASSERT_GE(d.size(), 1u);
  EXPECT_THAT(d.format("a.json"), HasSubstr("extends itself"));
}

TEST_F(PipelineExtends, ExtendsMustBeAPath) {
  write("derived.json", R"({"extends": 3, "nodes": {}})");
  Diagnostics d;
  EXPECT_FALSE(load("derived.json", d).has_value());
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.items()[0].location, "/extends");
}

TEST_F(PipelineExtends, RemovingANodeTheBaseLacksIsReported) {
  write("derived.json", R"({"extends": "base.json", "nodes": {"txet": null}})");
  Diagnostics d;
  EXPECT_FALSE(load("derived.json", d).has_value());
  ASSERT_EQ(d.size(), 1u) << d.format("derived.json");
  EXPECT_EQ(d.items()[0].location, "/nodes/txet");
  EXPECT_EQ(d.items()[0].kind, DiagnosticKind::UnknownNode);
}

// Read gets a second implementation with a parameter of its own.
void add_fixed_read(Registry& registry) {
  NodeDescriptor d = *registry.find("Read");
  d.impl = "fixed";
  d.default_impl = false;
  d.params = {ParamSpec::integer("value", 0, -1000, 1000, "the value, whatever the tile")};
  registry.add(std::move(d));
}

TEST_F(PipelineExtends, SetImplSwapsTheImplementationAndLeavesOutTheOthersParameters) {
  add_fixed_read(registry);
  const Pipeline p = load_valid("base.json", {"read.impl=fixed", "read.value=4"});
  const PipelineNode* read = p.find("read");
  EXPECT_EQ(read->descriptor->impl, "fixed");
  EXPECT_EQ(read->params.get_int("value"), 4);
  // offset, scale and mode are Read/scaled's: each is named in a note, none is an error.
  ASSERT_EQ(p.notes.size(), 3u);
  EXPECT_THAT(p.notes[0], HasSubstr("/nodes/read/params/"));
  EXPECT_THAT(p.notes[0], HasSubstr("Read/scaled's"));
}

TEST_F(PipelineExtends, AParameterNoImplementationDeclaresIsStillAnError) {
  add_fixed_read(registry);
  write("typo.json", R"({"extends": "base.json", "nodes": {"read": {"params": {"ofset": 1}}}})");
  Diagnostics d;
  EXPECT_FALSE(load("typo.json", d, {"read.impl=fixed"}).has_value());
  ASSERT_EQ(d.size(), 1u) << d.format("typo.json");
  EXPECT_EQ(d.items()[0].kind, DiagnosticKind::UnknownParameter);
  EXPECT_EQ(d.items()[0].location, "/nodes/read/params/ofset");
}

TEST_F(PipelineExtends, AnUnknownImplGivenBySetIsLocatedAtTheSet) {
  Diagnostics d;
  EXPECT_FALSE(load("base.json", d, {"read.impl=scaeld"}).has_value());
  ASSERT_EQ(d.size(), 1u) << d.format("base.json");
  EXPECT_EQ(d.items()[0].kind, DiagnosticKind::UnknownImpl);
  EXPECT_EQ(d.items()[0].location, "--set read.impl");
  EXPECT_THAT(d.items()[0].message, HasSubstr("did you mean 'scaled'"));

  Diagnostics not_a_name;
  EXPECT_FALSE(load("base.json", not_a_name, {"read.impl=3"}).has_value());
  ASSERT_EQ(not_a_name.size(), 1u);
  EXPECT_EQ(not_a_name.items()[0].location, "--set read.impl");
}

}  // namespace
}  // namespace utx::graph::test
