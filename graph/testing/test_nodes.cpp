#include "graph/testing/test_nodes.h"

#include <algorithm>

#include "graph/pipeline_load.h"

namespace utx::graph::test {

namespace {

class FunctionNode final : public Node {
 public:
  explicit FunctionNode(std::function<void(NodeContext&)> body) : body_(std::move(body)) {}
  void process(NodeContext& ctx) const override { body_(ctx); }

 private:
  std::function<void(NodeContext&)> body_;
};

NodeDescriptor base_descriptor(std::string type, std::string impl, Scope scope = Scope::PerTile) {
  NodeDescriptor d;
  d.type = std::move(type);
  d.impl = std::move(impl);
  d.scope = scope;
  d.default_impl = true;
  d.doc = "framework test node";
  return d;
}

}  // namespace

// The same sources as a texturing pipeline's, so the framework's tests read like real pipelines.
RunSources test_sources() {
  return {{"scene", "Scene", Scope::Global}, {"tile", "Tile", Scope::PerTile}};
}

void register_test_nodes(Registry& registry) {
  {
    NodeDescriptor d = base_descriptor("Base", "times", Scope::Global);
    d.inputs = {PortSpec::of<TestConfig>("config", "run configuration")};
    d.outputs = {PortSpec::of<IntValue>("base", "config.base * factor")};
    d.params = {ParamSpec::integer("factor", 1, 1, 100, "multiplier")};
    d.create = [](const Params& p) {
      const std::int64_t factor = p.get_int("factor");
      return std::make_unique<FunctionNode>([factor](NodeContext& ctx) {
        ctx.out("base", IntValue{ctx.in<TestConfig>("config").base * factor});
      });
    };
    registry.add(std::move(d));
  }
  {
    NodeDescriptor d = base_descriptor("Read", "scaled");
    d.inputs = {PortSpec::of<TestTile>("tile", "the tile")};
    d.outputs = {PortSpec::of<IntValue>("value", "tile.value * scale + offset")};
    d.params = {ParamSpec::integer("offset", 0, -1000, 1000, "added"),
                ParamSpec::real("scale", 1.0, 0.0, 10.0, "multiplier"),
                ParamSpec::choice("mode", "plain", {"plain", "negate"}, "sign"),
                ParamSpec::string("label", "", "free text"),
                ParamSpec::float_array("weights", {}, "unused weights, each in [0, 1]"),
                ParamSpec::string_array("fail_tiles", {}, "tiles for which the node throws"),
                ParamSpec::integer("cache_mb", 64, 0, {}, "does not change results").not_affecting_result()};
    d.params[4].min = 0.0;
    d.params[4].max = 1.0;
    d.create = [](const Params& p) {
      const std::int64_t offset = p.get_int("offset");
      const double scale = p.get_float("scale");
      const bool negate = p.get_string("mode") == "negate";
      const auto fail_tiles = p.get_string_array("fail_tiles");
      return std::make_unique<FunctionNode>([=](NodeContext& ctx) {
        if (std::find(fail_tiles.begin(), fail_tiles.end(), ctx.tile_id()) != fail_tiles.end())
          throw std::runtime_error("asked to fail on " + ctx.tile_id());
        const auto& tile = ctx.in<TestTile>("tile");
        const auto v = static_cast<std::int64_t>(static_cast<double>(tile.value) * scale) + offset;
        ctx.stat("value", static_cast<double>(v));
        ctx.out("value", IntValue{negate ? -v : v});
      });
    };
    registry.add(std::move(d));
  }
  {
    NodeDescriptor d = base_descriptor("Add", "plus");
    d.inputs = {PortSpec::of<IntValue>("a", "first"), PortSpec::of<IntValue>("b", "second"),
                PortSpec::of<IntValue>("c", "optional third", true)};
    d.outputs = {PortSpec::of<IntValue>("sum", "a + b (+ c)")};
    d.create = [](const Params&) {
      return std::make_unique<FunctionNode>([](NodeContext& ctx) {
        std::int64_t sum = ctx.in<IntValue>("a").value + ctx.in<IntValue>("b").value;
        if (ctx.has_input("c")) sum += ctx.in<IntValue>("c").value;
        ctx.out("sum", IntValue{sum});
      });
    };
    registry.add(std::move(d));
  }
  {
    NodeDescriptor d = base_descriptor("Describe", "decimal");
    d.inputs = {PortSpec::of<IntValue>("value", "a number")};
    d.outputs = {PortSpec::of<TextValue>("text", "the number in decimal")};
    d.create = [](const Params&) {
      return std::make_unique<FunctionNode>([](NodeContext& ctx) {
        ctx.out("text", TextValue{ctx.tile_id() + "=" + std::to_string(ctx.in<IntValue>("value").value)});
      });
    };
    registry.add(std::move(d));
  }
}

void add_hook_node(Registry& registry, const std::string& type, const std::string& impl, int concurrency,
                   std::vector<std::string> inputs, std::vector<std::string> outputs, Hook hook) {
  NodeDescriptor d = base_descriptor(type, impl);
  d.default_impl = registry.impls(type).empty();
  d.concurrency = concurrency;
  for (const auto& name : inputs)
    d.inputs.push_back(name == "tile" ? PortSpec::of<TestTile>(name, "the tile") : PortSpec::of<IntValue>(name, "input"));
  for (const auto& name : outputs) d.outputs.push_back(PortSpec::of<IntValue>(name, "output"));
  d.create = [hook, outputs](const Params&) {
    return std::make_unique<FunctionNode>([hook, outputs](NodeContext& ctx) {
      hook(ctx);
      for (const auto& name : outputs)
        if (!ctx.outputs().contains(name)) ctx.out(name, IntValue{0});
    });
  };
  registry.add(std::move(d));
}

Diagnostics validation_problems(Registry& registry, const std::string& json_text,
                                const std::vector<std::string>& overrides) {
  Diagnostics diagnostics;
  PluginLoader plugins;
  load_pipeline_text(json_text, ".", registry, plugins, test_sources(), overrides, diagnostics);
  return diagnostics;
}

Pipeline load_test_pipeline(Registry& registry, const std::string& json_text,
                            const std::vector<std::string>& overrides) {
  Diagnostics diagnostics;
  PluginLoader plugins;
  auto pipeline = load_pipeline_text(json_text, ".", registry, plugins, test_sources(), overrides, diagnostics);
  if (!pipeline) throw ValidationError("test pipeline", diagnostics);
  return std::move(*pipeline);
}

TileSource numbered_tiles(std::size_t n) {
  TileSource source;
  for (std::size_t i = 0; i < n; ++i) source.tile_ids.push_back("t" + std::to_string(i));
  source.load = [](const std::string& id) {
    const std::int64_t index = std::stoll(id.substr(1));
    return std::map<std::string, Packet>{{"tile", Packet::make(TestTile{id, index + 1})}};
  };
  return source;
}

RunReport run_test_pipeline(const Pipeline& pipeline, std::size_t tiles, const ExecutorOptions& options) {
  Executor executor(pipeline);
  return executor.run({{"scene", Packet::make(TestConfig{10})}}, numbered_tiles(tiles), options);
}

}  // namespace utx::graph::test
