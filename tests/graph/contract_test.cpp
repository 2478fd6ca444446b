// A node type's contract shared by its implementations, and parameters bound to Options fields.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "graph/node_docs.h"
#include "graph/param_table.h"
#include "graph/testing/test_nodes.h"

namespace utx::graph::test {
namespace {

using ::testing::HasSubstr;

struct Noop final : Node {
  void process(NodeContext&) const override {}
};

// "Combine": a, b required; hint optional; out. Shared parameter "gain".
NodeType combine_type() {
  NodeType t;
  t.type = "Combine";
  t.doc = "combines two values";
  t.inputs = {PortSpec::of<IntValue>("a", "first"), PortSpec::of<IntValue>("b", "second"),
              PortSpec::of<IntValue>("hint", "used by some implementations", true)};
  t.outputs = {PortSpec::of<IntValue>("out", "the result")};
  t.params = {ParamSpec::real("gain", 1.0, 0.0, 10.0, "shared by every implementation")};
  return t;
}

NodeImpl combine_impl(std::string name) {
  NodeImpl i;
  i.type = "Combine";
  i.impl = std::move(name);
  i.doc = "an implementation";
  i.create = [](const Params&) -> std::unique_ptr<Node> { return std::make_unique<Noop>(); };
  return i;
}

NodeDescriptor combine_descriptor(std::string impl) {
  NodeDescriptor d;
  d.type = "Combine";
  d.impl = std::move(impl);
  d.inputs = combine_type().inputs;
  d.outputs = combine_type().outputs;
  d.create = [](const Params&) -> std::unique_ptr<Node> { return std::make_unique<Noop>(); };
  return d;
}

std::string rejection(Registry& r, NodeDescriptor d) {
  try {
    r.add(std::move(d));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

std::string rejection(Registry& r, NodeImpl i) {
  try {
    r.add_impl(std::move(i));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(NodeContract, AnImplementationGetsTheTypesPortsAndSharedParametersFirst) {
  Registry r;
  r.add_type(combine_type());
  NodeImpl uses_hint = combine_impl("with_hint");
  uses_hint.required_inputs = {"hint"};
  uses_hint.params = {ParamSpec::integer("rounds", 3, 1, 9, "its own")};
  r.add_impl(uses_hint);
  r.add_impl(combine_impl("plain"));

  const NodeDescriptor* with_hint = r.find("Combine", "with_hint");
  const NodeDescriptor* plain = r.find("Combine", "plain");
  ASSERT_NE(with_hint, nullptr);
  ASSERT_NE(plain, nullptr);
  ASSERT_EQ(with_hint->inputs.size(), 3u);
  EXPECT_FALSE(with_hint->inputs[2].optional) << "the implementation requires the type's optional input";
  EXPECT_TRUE(plain->inputs[2].optional);
  ASSERT_EQ(with_hint->params.size(), 2u);
  EXPECT_EQ(with_hint->params[0].name, "gain");
  EXPECT_EQ(with_hint->params[1].name, "rounds");
  ASSERT_EQ(plain->params.size(), 1u);
  ASSERT_EQ(r.own_params(*with_hint).size(), 1u);
  EXPECT_EQ(r.own_params(*with_hint)[0]->name, "rounds");
  EXPECT_TRUE(r.own_params(*plain).empty());
  EXPECT_EQ(with_hint->outputs[0].name, "out");
}

TEST(NodeContract, TheRegistryRejectsADescriptorWhosePortsDiffer) {
  Registry r;
  r.add_type(combine_type());
  NodeDescriptor renamed = combine_descriptor("renamed");
  renamed.inputs[1].name = "second";
  const std::string why = rejection(r, renamed);
  EXPECT_THAT(why, HasSubstr("Combine/renamed does not fit the contract of node type Combine"));
  EXPECT_THAT(why, HasSubstr("input 'b' (Int) is missing"));
  EXPECT_THAT(why, HasSubstr("input 'second' (Int) is not a port of the type"));

  NodeDescriptor retyped = combine_descriptor("retyped");
  retyped.outputs[0] = PortSpec::of<TextValue>("out", "text");
  EXPECT_THAT(rejection(r, retyped), HasSubstr("output 'out' is Text, the type declares Int"));

  NodeDescriptor global = combine_descriptor("global");
  global.scope = Scope::Global;
  EXPECT_THAT(rejection(r, global), HasSubstr("scope is global, the type's is per-tile"));

  // The same ports may require the optional input; they fit.
  NodeDescriptor requires_hint = combine_descriptor("requires_hint");
  requires_hint.inputs[2].optional = false;
  EXPECT_EQ(rejection(r, requires_hint), "accepted");
  EXPECT_FALSE(r.find("Combine", "requires_hint")->inputs[2].optional);
  EXPECT_EQ(r.find("Combine", "requires_hint")->params.size(), 1u) << "the shared parameter is added";
}

TEST(NodeContract, TheFirstDescriptorOfAnUnregisteredTypeDefinesItsContract) {
  Registry r;
  r.add(combine_descriptor("first"));
  NodeDescriptor fewer = combine_descriptor("fewer");
  fewer.inputs.pop_back();
  EXPECT_THAT(rejection(r, fewer), HasSubstr("input 'hint' (Int) is missing"));
  EXPECT_THROW(r.add_type(combine_type()), std::invalid_argument);
}

TEST(NodeContract, ImplementationsMustNameARegisteredTypeAndItsOptionalInputs) {
  Registry r;
  EXPECT_THAT(rejection(r, combine_impl("orphan")), HasSubstr("node type 'Combine' is not registered"));
  r.add_type(combine_type());
  NodeImpl bad = combine_impl("bad");
  bad.required_inputs = {"a", "nope"};
  bad.params = {ParamSpec::real("gain", 2.0, 0.0, 10.0, "again")};
  const std::string why = rejection(r, bad);
  EXPECT_THAT(why, HasSubstr("required input 'a' is required by the type already"));
  EXPECT_THAT(why, HasSubstr("required input 'nope' is not an input of the type"));
  EXPECT_THAT(why, HasSubstr("parameter 'gain' is one the type shares"));
  EXPECT_EQ(r.find("Combine", "bad"), nullptr);
  EXPECT_THROW(r.add_type(combine_type()), std::invalid_argument);
}

TEST(NodeContract, OneWiringFitsEveryImplementation) {
  Registry r;
  register_test_nodes(r);
  r.add_type(combine_type());
  NodeImpl uses_hint = combine_impl("with_hint");
  uses_hint.required_inputs = {"hint"};
  r.add_impl(uses_hint);
  r.add_impl(combine_impl("plain"));
  auto pipeline = [](const std::string& impl, bool wire_hint) {
    return R"({"nodes": {
      "read": {"type": "Read", "inputs": {"tile": "tile"}},
      "c": {"type": "Combine", "impl": ")" + impl + R"(", "inputs": {"a": "read.value", "b": "read.value")" +
           (wire_hint ? R"(, "hint": "read.value")" : "") + "}}}}";
  };
  EXPECT_TRUE(validation_problems(r, pipeline("plain", true)).empty()) << "a wired optional port it does not use";
  EXPECT_TRUE(validation_problems(r, pipeline("with_hint", true)).empty());
  EXPECT_TRUE(validation_problems(r, pipeline("plain", false)).empty());
  const Diagnostics missing = validation_problems(r, pipeline("with_hint", false));
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing.items()[0].location, "/nodes/c/inputs");
  EXPECT_EQ(missing.items()[0].kind, DiagnosticKind::UnconnectedInput);
  EXPECT_THAT(missing.items()[0].message, HasSubstr("required input 'hint' (Int) is not connected"));
}

TEST(NodeContract, InspectShowsTheContractOnceAndEachImplementationsOwnParameters) {
  Registry r;
  r.add_type(combine_type());
  NodeImpl uses_hint = combine_impl("with_hint");
  uses_hint.required_inputs = {"hint"};
  uses_hint.params = {ParamSpec::integer("rounds", 3, 1, 9, "its own")};
  r.add_impl(uses_hint);
  r.add_impl(combine_impl("plain"));
  const std::string text = describe_type_text(r, "Combine");
  EXPECT_THAT(text, HasSubstr("hint : Int (optional; required by with_hint)"));
  auto count = [&](const std::string& needle) {
    std::size_t n = 0;
    for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("gain : float"), 1u) << text;
  EXPECT_EQ(count("a : Int"), 1u) << text;
  EXPECT_EQ(count("rounds : int"), 1u) << text;
  EXPECT_THAT(text, HasSubstr("requires: hint"));
  const std::string markdown = describe_type_markdown(r, "Combine");
  EXPECT_THAT(markdown, HasSubstr("| `hint` | in (optional; required by `with_hint`) | Int |"));
  EXPECT_THAT(markdown, HasSubstr("No parameters of its own."));
}

enum class Shape { Round, Square };

struct ExampleOptions {
  double sigma = 1.5;
  float weight = 0.25f;
  int passes = 3;
  std::int64_t budget = 1000;
  bool enabled = true;
  Shape shape = Shape::Square;
  int not_a_parameter = 7;
};

ParamTable<ExampleOptions> example_table() {
  return ParamTable<ExampleOptions>()
      .real("sigma", &ExampleOptions::sigma, 0.0, 10.0, "s")
      .real("weight", &ExampleOptions::weight, 0.0, 1.0, "w")
      .integer("passes", &ExampleOptions::passes, 1, 8, "p")
      .integer("budget", &ExampleOptions::budget, 0, std::nullopt, "b")
      .not_affecting_result()
      .boolean("enabled", &ExampleOptions::enabled, "e")
      .choice("shape", &ExampleOptions::shape, {{"round", Shape::Round}, {"square", Shape::Square}}, "sh");
}

TEST(ParamTable, DefaultsComeFromTheFieldsInitialisers) {
  const auto table = example_table();
  const auto& specs = table.specs();
  ASSERT_EQ(specs.size(), 6u);
  EXPECT_EQ(specs[0].default_value, 1.5);
  EXPECT_EQ(specs[1].default_value, 0.25);
  EXPECT_EQ(specs[2].default_value, 3);
  EXPECT_TRUE(specs[2].default_value.is_number_integer());
  EXPECT_EQ(specs[3].default_value, 1000);
  EXPECT_FALSE(specs[3].affects_result);
  EXPECT_TRUE(specs[2].affects_result);
  EXPECT_EQ(specs[4].default_value, true);
  EXPECT_EQ(specs[5].default_value, "square");
  EXPECT_EQ(specs[5].choices, (std::vector<std::string>{"round", "square"}));
  EXPECT_EQ(specs[2].min, 1.0);
  EXPECT_EQ(specs[2].max, 8.0);
}

TEST(ParamTable, ReadSetsEveryBoundFieldAndLeavesTheOthers) {
  const auto table = example_table();
  const Params params(nlohmann::json{{"sigma", 4.0}, {"weight", 0.5}, {"passes", 6}, {"budget", 12},
                                     {"enabled", false}, {"shape", "round"}});
  const ExampleOptions o = table.read(params);
  EXPECT_EQ(o.sigma, 4.0);
  EXPECT_EQ(o.weight, 0.5f);
  EXPECT_EQ(o.passes, 6);
  EXPECT_EQ(o.budget, 12);
  EXPECT_FALSE(o.enabled);
  EXPECT_EQ(o.shape, Shape::Round);
  EXPECT_EQ(o.not_a_parameter, 7);
  EXPECT_EQ(table.value_of(o, "shape"), "round");
}

TEST(ParamTable, CheckAppliesTheDeclaredRangesToOptionsBuiltInCode) {
  const auto table = example_table();
  EXPECT_EQ(table.check(ExampleOptions{}), "");
  ExampleOptions too_many;
  too_many.passes = 9;
  EXPECT_EQ(table.check(too_many), "passes must be <= 8 (got 9)");
  ExampleOptions negative;
  negative.sigma = -1;
  EXPECT_THAT(table.check(negative), HasSubstr("sigma must be >= 0"));
  ExampleOptions odd_shape;
  odd_shape.shape = static_cast<Shape>(5);
  EXPECT_EQ(table.check(odd_shape), "shape holds a value that is none of its choices");
}

TEST(ParamTable, RejectsADefaultThatIsNoneOfItsChoicesAndATwiceDeclaredName) {
  EXPECT_THROW(ParamTable<ExampleOptions>().choice("shape", &ExampleOptions::shape, {{"round", Shape::Round}}, "d"),
               std::logic_error);
  EXPECT_THROW(ParamTable<ExampleOptions>()
                   .integer("passes", &ExampleOptions::passes, 1, 8, "p")
                   .integer("passes", &ExampleOptions::not_a_parameter, 1, 8, "again"),
               std::logic_error);
}

TEST(ParamReadLog, RecordsTheNamesANodeRead) {
  ParamReadLog log;
  const Params params(nlohmann::json{{"a", 1}, {"b", 2}}, &log);
  EXPECT_EQ(params.get_int("a"), 1);
  EXPECT_EQ(log.names, (std::set<std::string>{"a"}));
}

}  // namespace
}  // namespace utx::graph::test
