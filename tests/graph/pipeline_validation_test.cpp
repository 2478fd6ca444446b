// Every validation error the pipeline loader reports, each with its location.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "graph/json_location.h"
#include "graph/pipeline_load.h"
#include "graph/testing/test_nodes.h"

namespace utx::graph::test {
namespace {

using ::testing::HasSubstr;

class PipelineValidation : public ::testing::Test {
 protected:
  void SetUp() override { register_test_nodes(registry); }

  // The message of the one diagnostic at `location`; fails the test if there is not exactly one.
  static std::string message_at(const Diagnostics& d, const std::string& location) {
    std::vector<std::string> found;
    for (const auto& item : d.items())
      if (item.location == location) found.push_back(item.message);
    EXPECT_EQ(found.size(), 1u) << "diagnostics:\n" << d.format("p");
    return found.empty() ? std::string{} : found.front();
  }

  // The kind of the one diagnostic at `location`.
  static std::string kind_at(const Diagnostics& d, const std::string& location) {
    std::vector<std::string> found;
    for (const auto& item : d.items())
      if (item.location == location) found.push_back(to_string(item.kind));
    EXPECT_EQ(found.size(), 1u) << "diagnostics:\n" << d.format("p");
    return found.empty() ? std::string{} : found.front();
  }

  Registry registry;
};

const char* kValid = R"({"name": "demo", "nodes": {
  "text": {"type": "Describe", "inputs": {"value": "sum.sum"}},
  "sum":  {"type": "Add", "inputs": {"a": "read.value", "b": "base.base"}},
  "read": {"type": "Read", "params": {"offset": 3, "mode": "negate"}, "inputs": {"tile": "tile"}},
  "base": {"type": "Base", "impl": "times", "inputs": {"config": "scene"}}
}})";

TEST_F(PipelineValidation, ValidPipelineIsOrderedByDependencyWhateverTheFileOrder) {
  const Pipeline p = load_test_pipeline(registry, kValid);
  std::vector<std::string> order;
  for (const auto& n : p.nodes) order.push_back(n.name);
  EXPECT_EQ(order, (std::vector<std::string>{"base", "read", "sum", "text"}));
  EXPECT_EQ(p.find("read")->params.get_int("offset"), 3);
  EXPECT_EQ(p.find("read")->params.get_float("scale"), 1.0);  // default filled in
  EXPECT_EQ(p.find("read")->params.get_string("mode"), "negate");
  EXPECT_EQ(p.max_tiles_in_flight, 2);
  EXPECT_EQ(p.on_error, OnError::Continue);
}

TEST_F(PipelineValidation, SyntaxErrorGivesLineAndColumn) {
  const auto d = validation_problems(registry, "{\n  \"nodes\": {\n    \"a\": {\"type\": \"Read\",,}\n  }\n}");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.items()[0].location, "line 3, column 26");
  EXPECT_THAT(d.items()[0].message, HasSubstr("invalid JSON"));
}

TEST_F(PipelineValidation, ByteOffsetToLineColumn) {
  const std::string text = "ab\ncd\n\nef";
  EXPECT_EQ(format_position(position_of_byte(text, 1)), "line 1, column 1");
  EXPECT_EQ(format_position(position_of_byte(text, 5)), "line 2, column 2");
  EXPECT_EQ(format_position(position_of_byte(text, 9)), "line 4, column 2");
  EXPECT_EQ(format_position(position_of_byte(text, 0)), "line 1, column 1");
}

TEST_F(PipelineValidation, UnknownTypeListsRegisteredTypes) {
  const auto d = validation_problems(registry, R"({"nodes": {"x": {"type": "Raed", "inputs": {"tile": "tile"}}}})");
  const std::string m = message_at(d, "/nodes/x/type");
  EXPECT_THAT(m, HasSubstr("unknown node type 'Raed'"));
  EXPECT_THAT(m, HasSubstr("did you mean 'Read'"));
  EXPECT_THAT(m, HasSubstr("Add, Base, Describe, Read"));
}

TEST_F(PipelineValidation, UnknownImplListsRegisteredImpls) {
  const auto d = validation_problems(registry, R"({"nodes": {"x": {"type": "Read", "impl": "fast", "inputs": {"tile": "tile"}}}})");
  const std::string m = message_at(d, "/nodes/x/impl");
  EXPECT_THAT(m, HasSubstr("unknown impl 'fast'"));
  EXPECT_THAT(m, HasSubstr("scaled (default)"));
}

TEST_F(PipelineValidation, UnknownParameterSuggestsTheClosestName) {
  const auto d = validation_problems(registry, R"({"nodes": {"x": {"type": "Read", "params": {"ofset": 1}, "inputs": {"tile": "tile"}}}})");
  const std::string m = message_at(d, "/nodes/x/params/ofset");
  EXPECT_THAT(m, HasSubstr("unknown parameter 'ofset'"));
  EXPECT_THAT(m, HasSubstr("did you mean 'offset'"));
}

TEST_F(PipelineValidation, WrongParameterTypes) {
  const auto d = validation_problems(registry, R"({"nodes": {"x": {"type": "Read", "inputs": {"tile": "tile"},
    "params": {"offset": 1.5, "scale": "big", "label": 3, "fail_tiles": "t1", "weights": [0.5, "x"]}}}})");
  EXPECT_THAT(message_at(d, "/nodes/x/params/offset"), HasSubstr("expected an integer"));
  EXPECT_THAT(message_at(d, "/nodes/x/params/scale"), HasSubstr("expected a number"));
  EXPECT_THAT(message_at(d, "/nodes/x/params/label"), HasSubstr("expected a string"));
  EXPECT_THAT(message_at(d, "/nodes/x/params/fail_tiles"), HasSubstr("expected an array of string"));
  EXPECT_THAT(message_at(d, "/nodes/x/params/weights"), HasSubstr("element 1: expected a number"));
  EXPECT_EQ(d.size(), 5u);
}

TEST_F(PipelineValidation, OutOfRangeAndNotAChoice) {
  const auto d = validation_problems(registry, R"({"nodes": {"x": {"type": "Read", "inputs": {"tile": "tile"},
    "params": {"offset": 1001, "scale": -0.1, "mode": "twice", "weights": [0.5, 1.5]}}}})");
  EXPECT_THAT(message_at(d, "/nodes/x/params/offset"), HasSubstr("must be <= 1000"));
  EXPECT_THAT(message_at(d, "/nodes/x/params/scale"), HasSubstr("must be >= 0"));
  EXPECT_THAT(message_at(d, "/nodes/x/params/mode"), HasSubstr("'twice' is not one of: plain, negate"));
  EXPECT_THAT(message_at(d, "/nodes/x/params/weights"), HasSubstr("element 1: must be <= 1"));
}

TEST_F(PipelineValidation, BoundaryValuesAreAccepted) {
  EXPECT_TRUE(validation_problems(registry, R"({"nodes": {"x": {"type": "Read", "inputs": {"tile": "tile"},
    "params": {"offset": 1000, "scale": 0, "weights": [0, 1]}}}})").empty());
}

TEST_F(PipelineValidation, RequiredInputNotConnected) {
  const auto d = validation_problems(registry, R"({"nodes": {
    "r": {"type": "Read", "inputs": {"tile": "tile"}},
    "s": {"type": "Add", "inputs": {"a": "r.value"}}}})");
  EXPECT_THAT(message_at(d, "/nodes/s/inputs"), HasSubstr("required input 'b' (Int) is not connected"));
  EXPECT_EQ(d.size(), 1u);  // the optional 'c' is fine
}

TEST_F(PipelineValidation, ConnectionsToUnknownNodePortOrSource) {
  const auto d = validation_problems(registry, R"({"nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tiles"}},
    "s": {"type": "Add", "inputs": {"a": "raed.value", "b": "read.valeu", "d": "read.value"}}}})");
  EXPECT_THAT(message_at(d, "/nodes/read/inputs/tile"), HasSubstr("unknown run source 'tiles' (did you mean 'tile'?)"));
  EXPECT_THAT(message_at(d, "/nodes/s/inputs/a"), HasSubstr("unknown node 'raed' (did you mean 'read'?)"));
  EXPECT_THAT(message_at(d, "/nodes/s/inputs/b"), HasSubstr("no output port 'valeu' (did you mean 'value'?)"));
  EXPECT_THAT(message_at(d, "/nodes/s/inputs/d"), HasSubstr("unknown input port 'd'"));
}

TEST_F(PipelineValidation, NodeUsedAsSourceIsExplained) {
  const auto d = validation_problems(registry, R"({"nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tile"}},
    "t": {"type": "Describe", "inputs": {"value": "read"}}}})");
  EXPECT_THAT(message_at(d, "/nodes/t/inputs/value"), HasSubstr("'read' is a node: write 'read.PORT'"));
}

TEST_F(PipelineValidation, PortTypeMismatch) {
  const auto d = validation_problems(registry, R"({"nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tile"}},
    "text": {"type": "Describe", "inputs": {"value": "read.value"}},
    "s": {"type": "Add", "inputs": {"a": "text.text", "b": "scene"}}}})");
  EXPECT_THAT(message_at(d, "/nodes/s/inputs/a"), HasSubstr("port type mismatch: input 'a' expects Int but 'text.text' is Text"));
  EXPECT_THAT(message_at(d, "/nodes/s/inputs/b"), HasSubstr("expects Int but 'scene' is Scene"));
}

TEST_F(PipelineValidation, DuplicateNodeName) {
  const auto d = validation_problems(registry, R"({"nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tile"}},
    "read": {"type": "Read", "inputs": {"tile": "tile"}, "params": {"offset": 2}}}})");
  EXPECT_THAT(message_at(d, "/nodes/read"), HasSubstr("duplicate node name 'read'"));
}

TEST_F(PipelineValidation, DuplicateParameterKey) {
  const auto d = validation_problems(registry, R"({"nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tile"}, "params": {"offset": 1, "offset": 2}}}})");
  EXPECT_THAT(message_at(d, "/nodes/read/params/offset"), HasSubstr("duplicate key 'offset'"));
}

TEST_F(PipelineValidation, CycleIsNamed) {
  const auto d = validation_problems(registry, R"({"nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tile"}},
    "a": {"type": "Add", "inputs": {"a": "read.value", "b": "c.sum"}},
    "b": {"type": "Add", "inputs": {"a": "a.sum", "b": "read.value"}},
    "c": {"type": "Add", "inputs": {"a": "b.sum", "b": "read.value"}}}})");
  ASSERT_EQ(d.size(), 1u) << d.format("p");
  EXPECT_THAT(d.items()[0].message, HasSubstr("cycle: "));
  EXPECT_THAT(d.items()[0].message, ::testing::AnyOf(HasSubstr("a -> b -> c -> a"), HasSubstr("b -> c -> a -> b"),
                                                     HasSubstr("c -> a -> b -> c")));
}

TEST_F(PipelineValidation, GlobalNodeFedByPerTileOutput) {
  Registry r;
  register_test_nodes(r);
  NodeDescriptor d;
  d.type = "Summarise";
  d.impl = "all";
  d.scope = Scope::Global;
  d.inputs = {PortSpec::of<IntValue>("value", "per-tile value"), PortSpec::of<TestTile>("tile", "a tile")};
  d.outputs = {PortSpec::of<IntValue>("total", "sum")};
  d.create = [](const Params&) -> std::unique_ptr<Node> { return nullptr; };
  r.add(std::move(d));
  const auto diags = validation_problems(r, R"({"nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tile"}},
    "total": {"type": "Summarise", "inputs": {"value": "read.value", "tile": "tile"}}}})");
  EXPECT_THAT(message_at(diags, "/nodes/total/inputs/value"), HasSubstr("global node 'total' is fed by the per-tile output 'read.value'"));
  EXPECT_THAT(message_at(diags, "/nodes/total/inputs/tile"), HasSubstr("per-tile output 'tile'"));
}

TEST_F(PipelineValidation, StructuralMistakes) {
  const auto d = validation_problems(registry, R"({"nodez": {}, "on_error": "ignore", "max_tiles_in_flight": 0,
    "nodes": {"r": {"typ": "Read"}, "s": 3}})");
  EXPECT_THAT(message_at(d, "/nodez"), HasSubstr("did you mean 'nodes'"));
  EXPECT_THAT(message_at(d, "/on_error"), HasSubstr("\"continue\" or \"stop\""));
  EXPECT_THAT(message_at(d, "/max_tiles_in_flight"), HasSubstr(">= 1"));
  EXPECT_THAT(message_at(d, "/nodes/r/typ"), HasSubstr("did you mean 'type'"));
  EXPECT_THAT(message_at(d, "/nodes/r"), HasSubstr("has no 'type'"));
  EXPECT_THAT(message_at(d, "/nodes/s"), HasSubstr("must be an object"));
}

// Found by fuzz_pipeline: a node whose type was missing (reported while parsing) reached
// validate_pipeline, which returned a Pipeline with a null descriptor; an empty type was not
// reported at all.
TEST_F(PipelineValidation, NodeWithoutATypeNeverYieldsAPipeline) {
  Diagnostics parse_problems;
  const PipelineDocument doc = parse_pipeline_text(R"({"nodes": {"base": {"tyle": "Base"}}})", ".", parse_problems);
  ASSERT_EQ(parse_problems.size(), 2u) << parse_problems.format("p");  // the unknown key, the missing type
  Diagnostics validation;
  EXPECT_FALSE(validate_pipeline(doc, registry, test_sources(), {}, validation).has_value());

  const auto d = validation_problems(registry, R"({"nodes": {"a": {"type": ""}}})");
  EXPECT_THAT(message_at(d, "/nodes/a/type"), HasSubstr("'type' must be a non-empty string"));
}

TEST_F(PipelineValidation, OverridesAreAppliedAndValidatedWithTheirOwnLocation) {
  const Pipeline p = load_test_pipeline(registry, kValid, {"read.offset=7", "read.label=hello"});
  EXPECT_EQ(p.find("read")->params.get_int("offset"), 7);
  EXPECT_EQ(p.find("read")->params.get_string("label"), "hello");  // not JSON: taken as a string

  const auto d = validation_problems(registry, kValid, {"read.offset=5000", "read.ofset=1", "raed.offset=1", "read"});
  EXPECT_THAT(message_at(d, "--set read.offset"), HasSubstr("must be <= 1000"));
  EXPECT_THAT(message_at(d, "--set read.ofset"), HasSubstr("did you mean 'offset'"));
  EXPECT_THAT(message_at(d, "--set raed.offset"), HasSubstr("unknown node 'raed' (did you mean 'read'?)"));
  EXPECT_THAT(message_at(d, "--set read"), HasSubstr("NODE.PARAM=VALUE"));
}

TEST_F(PipelineValidation, FiveMistakesFileReportsAllFive) {
  Diagnostics d;
  PluginLoader plugins;
  const auto p = load_pipeline(std::filesystem::path(UTEXGEN_GRAPH_TEST_DATA) / "five_mistakes.json", registry, plugins,
                               test_sources(), {}, d);
  EXPECT_FALSE(p.has_value());
  ASSERT_EQ(d.size(), 5u) << d.format("five_mistakes.json");
  EXPECT_THAT(message_at(d, "/nodes/read/params/scael"), HasSubstr("did you mean 'scale'"));
  EXPECT_THAT(message_at(d, "/nodes/read/params/offset"), HasSubstr("must be <= 1000"));
  EXPECT_THAT(message_at(d, "/nodes/total/type"), HasSubstr("unknown node type 'Ad'"));
  EXPECT_THAT(message_at(d, "/nodes/text/inputs/value"), HasSubstr("unknown node 'sum'"));
  EXPECT_THAT(message_at(d, "/nodes/base/inputs"), HasSubstr("required input 'config'"));
}

TEST_F(PipelineValidation, UnreadableFileIsNamed) {
  Diagnostics d;
  PluginLoader plugins;
  EXPECT_FALSE(load_pipeline("/nonexistent/pipe.json", registry, plugins, test_sources(), {}, d).has_value());
  ASSERT_EQ(d.size(), 1u);
  EXPECT_THAT(d.format("/nonexistent/pipe.json"), HasSubstr("/nonexistent/pipe.json: error: cannot read the file"));
}

TEST_F(PipelineValidation, EveryProblemHasItsKind) {
  const auto d = validation_problems(registry, R"({"nodes": {
    "x": {"type": "Raed", "inputs": {"tile": "tile"}},
    "y": {"type": "Read", "impl": "fast", "inputs": {"tile": "tile"}},
    "read": {"type": "Read", "params": {"ofset": 1, "scale": -1}, "inputs": {"tile": "tiles"}},
    "s": {"type": "Add", "inputs": {"a": "raed.value", "b": "read.valeu", "d": "read.value"}},
    "t": {"type": "Describe", "inputs": {"value": "scene"}},
    "text": {"type": "Describe", "inputs": {"value": "t.text"}},
    "u": {"type": "Add", "inputs": {"a": "read.value"}},
    "bad.name": {"type": "Describe", "inputs": {"value": "read.value"}}}})",
                                     {"nobody.offset=1"});
  EXPECT_EQ(kind_at(d, "/nodes/x/type"), "unknown-type");
  EXPECT_EQ(kind_at(d, "/nodes/y/impl"), "unknown-impl");
  EXPECT_EQ(kind_at(d, "/nodes/read/params/ofset"), "unknown-parameter");
  EXPECT_EQ(kind_at(d, "/nodes/read/params/scale"), "invalid-parameter");
  EXPECT_EQ(kind_at(d, "/nodes/read/inputs/tile"), "unknown-source");
  EXPECT_EQ(kind_at(d, "/nodes/s/inputs/a"), "unknown-node");
  EXPECT_EQ(kind_at(d, "/nodes/s/inputs/b"), "unknown-port");
  EXPECT_EQ(kind_at(d, "/nodes/s/inputs/d"), "unknown-port");
  EXPECT_EQ(kind_at(d, "/nodes/u/inputs"), "unconnected-input");
  EXPECT_EQ(kind_at(d, "/nodes/bad.name"), "structure");
  EXPECT_EQ(kind_at(d, "--set nobody.offset"), "unknown-node");
  EXPECT_EQ(d.count(DiagnosticKind::PortTypeMismatch), 2u) << "Describe takes an Int, not the Scene (t) nor Text (text)";

  const auto cycle = validation_problems(registry, R"({"nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tile"}},
    "a": {"type": "Add", "inputs": {"a": "read.value", "b": "b.sum"}},
    "b": {"type": "Add", "inputs": {"a": "a.sum", "b": "read.value"}}}})");
  ASSERT_EQ(cycle.size(), 1u) << cycle.format("p");
  EXPECT_EQ(cycle.items()[0].kind, DiagnosticKind::Cycle);

  const auto syntax = validation_problems(registry, "{\"nodes\": {,}}");
  ASSERT_EQ(syntax.size(), 1u);
  EXPECT_EQ(syntax.items()[0].kind, DiagnosticKind::Syntax);
  EXPECT_EQ(validation_problems(registry, R"({"nodez": {}, "nodes": {}})").count(DiagnosticKind::Structure), 1u);

  Diagnostics unreadable;
  PluginLoader plugins;
  load_pipeline("/nonexistent/pipe.json", registry, plugins, test_sources(), {}, unreadable);
  ASSERT_EQ(unreadable.size(), 1u);
  EXPECT_EQ(unreadable.items()[0].kind, DiagnosticKind::Io);
}

TEST_F(PipelineValidation, AGlobalNodeFedPerTileIsAScopeMismatch) {
  NodeDescriptor d;
  d.type = "Summarise";
  d.impl = "all";
  d.scope = Scope::Global;
  d.inputs = {PortSpec::of<IntValue>("value", "per-tile value")};
  d.outputs = {PortSpec::of<IntValue>("total", "sum")};
  d.create = [](const Params&) -> std::unique_ptr<Node> { return nullptr; };
  registry.add(std::move(d));
  const auto diags = validation_problems(registry, R"({"nodes": {
    "read": {"type": "Read", "inputs": {"tile": "tile"}},
    "total": {"type": "Summarise", "inputs": {"value": "read.value"}}}})");
  EXPECT_EQ(kind_at(diags, "/nodes/total/inputs/value"), "scope-mismatch");
}

}  // namespace
}  // namespace utx::graph::test
