// Registry, parameters, NodeHarness, dot export, cache keys, progress sinks, edit distance.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "core/hash.h"
#include "graph/cache_key.h"
#include "graph/dot_export.h"
#include "graph/edit_distance.h"
#include "graph/harness.h"
#include "graph/interrupter.h"
#include "graph/progress.h"
#include "graph/testing/test_nodes.h"

namespace utx::graph::test {
struct Buffer {
  std::vector<int> values;
};
}  // namespace utx::graph::test
UTX_PORT_TYPE(utx::graph::test::Buffer, "Buffer");

namespace utx::graph::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

NodeDescriptor minimal(std::string type, std::string impl) {
  NodeDescriptor d;
  d.type = std::move(type);
  d.impl = std::move(impl);
  d.create = [](const Params&) -> std::unique_ptr<Node> { return nullptr; };
  return d;
}

TEST(Registry, RejectsDuplicatesTwoDefaultsAndBadDefaults) {
  Registry r;
  r.add(minimal("T", "a"));
  EXPECT_THROW(r.add(minimal("T", "a")), std::invalid_argument);
  auto d1 = minimal("U", "x");
  d1.default_impl = true;
  r.add(d1);
  auto d2 = minimal("U", "y");
  d2.default_impl = true;
  EXPECT_THROW(r.add(d2), std::invalid_argument);
  auto bad = minimal("V", "z");
  bad.params = {ParamSpec::integer("n", 50, 0, 10, "n")};
  try {
    r.add(bad);
    ADD_FAILURE() << "accepted a default outside its range";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("default of parameter 'n': must be <= 10"));
  }
  auto no_create = minimal("W", "w");
  no_create.create = nullptr;
  EXPECT_THROW(r.add(no_create), std::invalid_argument);
}

TEST(Registry, DefaultImplSelection) {
  Registry r;
  r.add(minimal("Single", "only"));
  EXPECT_EQ(r.find("Single")->impl, "only");  // one impl needs no default flag
  r.add(minimal("Multi", "a"));
  r.add(minimal("Multi", "b"));
  EXPECT_EQ(r.find("Multi"), nullptr);
  auto c = minimal("Multi", "c");
  c.default_impl = true;
  r.add(c);
  EXPECT_EQ(r.find("Multi")->impl, "c");
  EXPECT_EQ(r.find("Multi", "b")->impl, "b");
  EXPECT_EQ(r.impls("Multi").front()->impl, "c");
  EXPECT_EQ(r.types(), (std::vector<std::string>{"Multi", "Single"}));
}

TEST(Params, TypedGettersAndUndeclaredNames) {
  Params p(nlohmann::json{{"n", 3}, {"x", 2}, {"s", "hi"}, {"a", {1.5, 2}}});
  EXPECT_EQ(p.get_int("n"), 3);
  EXPECT_EQ(p.get_float("x"), 2.0);  // an integer literal is a fine float
  EXPECT_EQ(p.get_string("s"), "hi");
  EXPECT_EQ(p.get_float_array("a"), (std::vector<double>{1.5, 2}));
  EXPECT_THROW(p.get_int("missing"), std::logic_error);
}

TEST(Params, CheckValue) {
  EXPECT_EQ(check_param_value(ParamSpec::boolean("b", true, "d"), true), "");
  EXPECT_THAT(check_param_value(ParamSpec::boolean("b", true, "d"), 1), HasSubstr("expected a boolean"));
  EXPECT_THAT(check_param_value(ParamSpec::int_array("v", {}, "d"), {1, 2.5}), HasSubstr("element 1: expected an integer"));
  EXPECT_EQ(check_param_value(ParamSpec::string_array("v", {}, "d"), {"a", "b"}), "");
}

TEST(Packet, TakeMovesOnlyFromTheSoleHolderOfAValueItMade) {
  Packet sole = Packet::make(Buffer{std::vector<int>(1000, 7)});
  const int* storage = sole.get<Buffer>().values.data();
  const Buffer moved = sole.take<Buffer>();
  EXPECT_EQ(moved.values.data(), storage) << "the only holder gets the value itself";
  EXPECT_EQ(moved.values.size(), 1000u);
  EXPECT_TRUE(sole.empty());

  Packet first = Packet::make(Buffer{std::vector<int>(1000, 7)});
  const Packet second = first;  // another consumer of the same output
  const Buffer copied = first.take<Buffer>();
  EXPECT_NE(copied.values.data(), second.get<Buffer>().values.data());
  EXPECT_EQ(second.get<Buffer>().values, std::vector<int>(1000, 7)) << "the other holder still reads it whole";

  // A value someone else created const is never moved from, even by its only packet.
  auto outside = std::make_shared<const Buffer>(Buffer{std::vector<int>(10, 1)});
  Packet shared = Packet::share(outside);
  outside.reset();
  const Buffer from_shared = shared.take<Buffer>();
  EXPECT_EQ(from_shared.values, std::vector<int>(10, 1));
  EXPECT_THROW(Packet::make(IntValue{1}).take<Buffer>(), PacketTypeError);
}

TEST(NodeHarness, HandedOverInputsCanBeTakenWithoutACopy) {
  Registry r;
  NodeDescriptor d = minimal("Consume", "take");
  d.inputs = {PortSpec::of<Buffer>("in", "a buffer")};
  d.outputs = {PortSpec::of<Buffer>("out", "the same buffer")};
  d.create = [](const Params&) -> std::unique_ptr<Node> {
    struct Take final : Node {
      void process(NodeContext& ctx) const override { ctx.out("out", ctx.take<Buffer>("in")); }
    };
    return std::make_unique<Take>();
  };
  r.add(std::move(d));

  Packet handed = Packet::make(Buffer{std::vector<int>(100, 3)});
  const int* storage = handed.get<Buffer>().values.data();
  NodeHarness taker(r, "Consume");
  taker.hand_over("in", std::move(handed)).run();
  EXPECT_EQ(taker.output<Buffer>("out").values.data(), storage);
  const Packet released = taker.release_output("out");
  EXPECT_EQ(released.get<Buffer>().values.size(), 100u);
  EXPECT_THROW(taker.output_packet("out"), std::out_of_range);

  // input() keeps the harness's own reference, so the node gets a copy and the input stays whole.
  const Packet kept = Packet::make(Buffer{std::vector<int>(100, 3)});
  NodeHarness copier(r, "Consume");
  copier.input("in", kept).run();
  EXPECT_NE(copier.output<Buffer>("out").values.data(), kept.get<Buffer>().values.data());
  EXPECT_EQ(kept.get<Buffer>().values.size(), 100u);
}

TEST(NodeHarness, RunsOneNodeAndChecksItsInputs) {
  Registry r;
  register_test_nodes(r);
  NodeHarness h(r, "Read");
  h.param("offset", 5).param("mode", "negate").input("tile", TestTile{"x", 4}).tile("x").run();
  EXPECT_EQ(h.output<IntValue>("value").value, -9);
  EXPECT_EQ(h.stats().at("value"), 9);

  NodeHarness bad(r, "Read");
  bad.param("ofset", 5).param("scale", 100).input("tile", IntValue{1});
  try {
    bad.run();
    ADD_FAILURE() << "ran with bad parameters";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.diagnostics().size(), 3u) << e.what();
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'offset'"));
    EXPECT_THAT(e.what(), HasSubstr("expects Tile, got Int"));
    // The validator's kinds: NodeHarness runs the same checks.
    EXPECT_EQ(e.diagnostics().count(DiagnosticKind::UnknownParameter), 1u);
    EXPECT_EQ(e.diagnostics().count(DiagnosticKind::InvalidParameter), 1u);
    EXPECT_EQ(e.diagnostics().count(DiagnosticKind::PortTypeMismatch), 1u);
  }
  NodeHarness missing(r, "Read");
  try {
    missing.run();
    ADD_FAILURE() << "ran without its required input";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u) << e.what();
    EXPECT_EQ(e.diagnostics().items()[0].kind, DiagnosticKind::UnconnectedInput);
    EXPECT_THAT(e.what(), HasSubstr("required input 'tile' (Tile) is not connected"));
  }
  EXPECT_THROW(NodeHarness(r, "Read", "nope"), std::invalid_argument);
  NodeHarness fails(r, "Read");
  fails.param("fail_tiles", {"test"}).input("tile", TestTile{"test", 1});
  EXPECT_THROW(fails.run(), std::runtime_error);
}

TEST(EditDistance, Basics) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(closest_match("angle_limt_deg", {"angle_limit_deg", "zone"}), "angle_limit_deg");
  EXPECT_EQ(closest_match("zzzzzz", {"angle_limit_deg", "zone"}), "");
}

const char* kPipeline = R"({"name": "demo", "nodes": {
  "base": {"type": "Base", "params": {"factor": 3}, "inputs": {"config": "scene"}},
  "read": {"type": "Read", "params": {"offset": 100}, "inputs": {"tile": "tile"}},
  "sum":  {"type": "Add", "inputs": {"a": "read.value", "b": "base.base"}},
  "text": {"type": "Describe", "inputs": {"value": "sum.sum"}}}})";

TEST(DotExport, ShowsTypesImplsNonDefaultParamsAndDistinctSourcesAndGlobals) {
  Registry r;
  register_test_nodes(r);
  const std::string dot = to_dot(load_test_pipeline(r, kPipeline));
  EXPECT_THAT(dot, HasSubstr("digraph \"demo\""));
  EXPECT_THAT(dot, HasSubstr("\"source:tile\" [shape=ellipse"));
  EXPECT_THAT(dot, HasSubstr("\"base\" [shape=box3d"));
  EXPECT_THAT(dot, HasSubstr("read\\nRead/scaled\\noffset = 100\""));
  EXPECT_THAT(dot, Not(HasSubstr("scale = ")));  // defaults are not shown
  EXPECT_THAT(dot, HasSubstr("\"read\" -> \"sum\" [label=\"value -> a\\nInt\"]"));
  EXPECT_THAT(dot, HasSubstr("\"source:scene\" -> \"base\""));
}

TEST(CacheKey, ChangesWithResultAffectingInputsOnly) {
  Registry r;
  register_test_nodes(r);
  const auto keys = node_cache_keys(load_test_pipeline(r, kPipeline));
  EXPECT_EQ(keys, node_cache_keys(load_test_pipeline(r, kPipeline)));
  EXPECT_EQ(core::to_hex(keys.at("read")).size(), 16u);

  const auto cache_size = node_cache_keys(load_test_pipeline(r, kPipeline, {"read.cache_mb=512"}));
  EXPECT_EQ(cache_size, keys);  // not_affecting_result

  const auto offset = node_cache_keys(load_test_pipeline(r, kPipeline, {"read.offset=101"}));
  EXPECT_NE(offset.at("read"), keys.at("read"));
  EXPECT_NE(offset.at("text"), keys.at("text"));  // downstream follows
  EXPECT_EQ(offset.at("base"), keys.at("base"));  // not downstream

  // Writing a default explicitly is the same pipeline.
  EXPECT_EQ(node_cache_keys(load_test_pipeline(r, kPipeline, {"read.scale=1.0"})), keys);
}

// What an inner function sees through the Interrupter a NodeContext is: its reports reach the run's
// ProgressFn naming node and tile, and the run's cancel flag turns into Cancelled.
TEST(Interrupter, NodeContextForwardsProgressAndThrowsCancelledOnceTheFlagIsSet) {
  std::vector<ProgressEvent> events;
  std::atomic<bool> cancel{false};
  Params params;
  NodeContext ctx("bake", "t3", &params, {}, [&](const ProgressEvent& e) { events.push_back(e); }, &cancel);
  const Interrupter& interrupter = ctx;
  interrupter.progress(0.25, "charts");
  EXPECT_NO_THROW(interrupter.check_cancelled());
  cancel = true;
  EXPECT_THROW(interrupter.check_cancelled(), Cancelled);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].node, "bake");
  EXPECT_EQ(events[0].tile, "t3");
  EXPECT_DOUBLE_EQ(events[0].fraction, 0.25);
  EXPECT_EQ(events[0].message, "charts");

  EXPECT_NO_THROW(no_interrupter().check_cancelled());
  EXPECT_NO_THROW(no_interrupter().progress(0.5, "ignored"));
}

TEST(Progress, JsonLinesKeepsStartFinishAndThrottlesFractions) {
  std::ostringstream out;
  auto sink = make_json_lines_progress(out, std::chrono::hours(1));
  sink->run_started("demo", 2);
  sink->node_started("read", "t0");
  sink->progress({"read", "t0", 0.1, ""});
  sink->progress({"read", "t0", 0.2, ""});  // within the interval: dropped
  sink->progress({"read", "t0", 1.0, ""});  // completion is always shown
  sink->node_finished("read", "t0", NodeRunStatus::Ok);
  sink->tile_finished("t0", TileStatus::Done);
  std::vector<nlohmann::json> lines;
  std::istringstream in(out.str());
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 6u) << out.str();
  EXPECT_EQ(lines[0]["event"], "run_started");
  EXPECT_EQ(lines[2]["fraction"], 0.1);
  EXPECT_EQ(lines[3]["fraction"], 1.0);
  EXPECT_EQ(lines[4]["status"], "ok");
  EXPECT_EQ(lines[5]["event"], "tile_finished");
}

TEST(Progress, TerminalLineShowsTilesAndRunningNodes) {
  std::ostringstream out;
  auto sink = make_terminal_progress(out, std::chrono::milliseconds(0));
  sink->run_started("demo", 3);
  sink->node_started("bake", "t1");
  sink->progress({"bake", "t1", 0.5, ""});
  const std::string text = out.str();
  const std::string last = text.substr(text.rfind('\r'));
  EXPECT_THAT(last, HasSubstr("tiles 0/3"));
  EXPECT_THAT(last, HasSubstr("bake@t1 50%"));
  EXPECT_EQ(text.find('\n'), std::string::npos);  // one updating line
}

TEST(Progress, ExecutorReportsNodeEventsPerTile) {
  Registry r;
  register_test_nodes(r);
  const Pipeline p = load_test_pipeline(r, kPipeline);
  std::ostringstream out;
  auto sink = make_json_lines_progress(out, std::chrono::milliseconds(0));
  ExecutorOptions options;
  options.progress = sink.get();
  run_test_pipeline(p, 3, options);
  std::map<std::string, int> counts;
  std::istringstream in(out.str());
  for (std::string line; std::getline(in, line);) ++counts[nlohmann::json::parse(line)["event"].get<std::string>()];
  EXPECT_EQ(counts["node_started"], 1 + 3 * 3);  // base once, three per-tile nodes per tile
  EXPECT_EQ(counts["node_finished"], 10);
  EXPECT_EQ(counts["tile_finished"], 3);
  EXPECT_EQ(counts["run_finished"], 1);
}

}  // namespace
}  // namespace utx::graph::test
