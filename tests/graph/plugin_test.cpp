// The plugin loader's errors, and the nearest_view plugin switched in by "impl" alone.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "graph/pipeline_load.h"
#include "graph/plugin_api.h"
#include "graph/testing/test_nodes.h"
#include "nodes/common/candidates.h"
#include "nodes/common/labeling.h"
#include "nodes/common/photo_scores.h"
#include "nodes/common/run_inputs.h"

namespace utx::graph::test {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kFixtures = UTEXGEN_GRAPH_FIXTURE_DIR;
const std::filesystem::path kPlugins = UTEXGEN_PLUGIN_DIR;

std::string load_error(const std::filesystem::path& file) {
  Registry registry;
  PluginLoader loader;
  try {
    loader.load(file, registry);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "(loaded)";
}

TEST(PluginLoader, WrongAbiVersionIsRefusedWithBothVersions) {
  const auto file = kFixtures / "wrong_abi_plugin.so";
  const std::string expected = "built for ABI " + std::to_string(kPluginAbiVersion + 1) + ", this utexgen has ABI " +
                               std::to_string(kPluginAbiVersion);
  const std::string error = load_error(file);
  EXPECT_THAT(error, HasSubstr(file.string()));
  EXPECT_THAT(error, HasSubstr(expected));
}

TEST(PluginLoader, MissingFileIsNamed) {
  const std::string error = load_error(kFixtures / "no_such_plugin.so");
  EXPECT_THAT(error, HasSubstr("no_such_plugin.so: plugin file not found"));
}

TEST(PluginLoader, MissingEntryPointIsNamed) {
  const std::string error = load_error(kFixtures / "no_entry_plugin.so");
  EXPECT_THAT(error, HasSubstr("no_entry_plugin.so: not a utexgen plugin: missing entry point 'utexgen_plugin'"));
}

TEST(PluginLoader, NotASharedLibraryGivesDlerrorText) {
  const std::string error = load_error(std::filesystem::path(UTEXGEN_GRAPH_TEST_DATA) / "five_mistakes.json");
  EXPECT_THAT(error, HasSubstr("five_mistakes.json: cannot load plugin: "));
  EXPECT_THAT(error, HasSubstr("invalid ELF header"));
}

TEST(PluginLoader, PipelinePluginErrorsAreLocated) {
  Registry registry;
  register_test_nodes(registry);
  PluginLoader loader;
  Diagnostics d;
  load_pipeline_text(R"({"plugins": ["missing.so", "wrong_abi_plugin.so"], "nodes": {}})", kFixtures, registry, loader,
                     test_sources(), {}, d);
  ASSERT_EQ(d.size(), 2u) << d.format("p");
  EXPECT_EQ(d.items()[0].location, "/plugins/0");
  EXPECT_THAT(d.items()[0].message, HasSubstr("missing.so: plugin file not found"));
  EXPECT_EQ(d.items()[1].location, "/plugins/1");
  EXPECT_THAT(d.items()[1].message, HasSubstr("ABI mismatch"));
  EXPECT_EQ(d.count(DiagnosticKind::Plugin), 2u);
}

TEST(PluginLoader, DirectoryLoadReportsEachBadFileAndLoadsTheGoodOnes) {
  Registry registry;
  PluginLoader loader;
  Diagnostics d;
  loader.load_directory(kFixtures, registry, d);
  EXPECT_EQ(d.size(), 2u) << d.format("dir");  // no_entry and wrong_abi
  EXPECT_TRUE(registry.all().empty());
  const std::filesystem::path good = UTEXGEN_GRAPH_FIXTURE_NODES_DIR;
  loader.load_directory(good, registry, d);
  EXPECT_EQ(d.size(), 2u);
  EXPECT_NE(registry.find("Read"), nullptr);  // from test_nodes_plugin.so
  loader.load(good / "test_nodes_plugin.so", registry);  // again: a no-op, not a duplicate
  EXPECT_EQ(loader.loaded().size(), 1u);
}

TEST(PluginSearch, OrderIsCliThenEnvironmentThenNextToTheExecutable) {
  const auto dirs = plugin_search_dirs({"/cli"}, "/env/a::/env/b", "/opt/utexgen/bin/utexgen");
  const std::vector<std::filesystem::path> expected = {"/cli", "/env/a", "/env/b", "/opt/utexgen/plugins"};
  EXPECT_EQ(dirs, expected);
}

// Stand-in for the built-in GraphCutSelect: always the first usable candidate.
void add_first_candidate_select(Registry& registry) {
  NodeDescriptor d;
  d.type = "GraphCutSelect";
  d.impl = "first_candidate";
  d.default_impl = true;
  d.inputs = {PortSpec::of<nodes::TileInput>("tile", "tile"), PortSpec::of<nodes::Candidates>("candidates", "c"),
              PortSpec::of<nodes::PhotoScores>("scores", "s")};
  d.outputs = {PortSpec::of<nodes::Labeling>("labeling", "l")};
  struct First : Node {
    void process(NodeContext& ctx) const override {
      const auto& c = ctx.in<nodes::Candidates>("candidates");
      const auto& s = ctx.in<nodes::PhotoScores>("scores");
      nodes::Labeling l;
      for (std::size_t f = 0; f < c.num_faces(); ++f) {
        std::int32_t view = nodes::kNoView;
        for (auto e = c.face_offsets[f]; e < c.face_offsets[f + 1] && view == nodes::kNoView; ++e)
          if (!s.outlier[e]) view = static_cast<std::int32_t>(c.entries[e].view);
        l.face_view.push_back(view);
      }
      ctx.out("labeling", std::move(l));
    }
  };
  d.create = [](const Params&) { return std::make_unique<First>(); };
  registry.add(std::move(d));
}

// A strip of 4 faces (0-1-2-3 edge-adjacent), face 3 seen by nobody usable.
// Face: candidates (view, cos): outliers marked *.
//   0: (0, 0.2) (1, 0.9)       1: (0, 0.5) (1, 0.8)
//   2: (0, 0.7) (2, 0.7)       3: (1, 0.9)*
void add_hand_made_inputs(Registry& registry) {
  NodeDescriptor d;
  d.type = "HandMade";
  d.impl = "strip";
  d.outputs = {PortSpec::of<nodes::TileInput>("tile", "a 4-face strip"), PortSpec::of<nodes::Candidates>("candidates", "c"),
               PortSpec::of<nodes::PhotoScores>("scores", "s")};
  struct Strip : Node {
    void process(NodeContext& ctx) const override {
      auto mesh = std::make_shared<scene::TriangleMesh>();
      for (int i = 0; i < 6; ++i) mesh->vertices.emplace_back(static_cast<float>(i / 2), static_cast<float>(i % 2), 0.f);
      mesh->faces = {{0, 2, 1}, {1, 2, 3}, {2, 4, 3}, {3, 4, 5}};
      nodes::TileInput tile;
      tile.id = ctx.tile_id();
      tile.mesh = mesh;
      nodes::Candidates c;
      c.face_offsets = {0, 2, 4, 6, 7};
      auto cand = [](std::uint32_t view, float cos) { return nodes::Candidate{view, nodes::PairStatus::Visible, cos, 1, 1}; };
      c.entries = {cand(0, .2f), cand(1, .9f), cand(0, .5f), cand(1, .8f), cand(0, .7f), cand(2, .7f), cand(1, .9f)};
      nodes::PhotoScores s;
      s.quality.assign(7, 1.f);
      s.mean_color.assign(7, Eigen::Vector3f::Zero());
      s.outlier = {0, 0, 0, 0, 0, 0, 1};
      ctx.out("tile", std::move(tile));
      ctx.out("candidates", std::move(c));
      ctx.out("scores", std::move(s));
    }
  };
  d.create = [](const Params&) { return std::make_unique<Strip>(); };
  registry.add(std::move(d));
}

std::string selection_pipeline(const std::string& impl_line) {
  return R"({"plugins": ["nearest_view.so"], "nodes": {
    "inputs": {"type": "HandMade"},
    "select": {"type": "GraphCutSelect", )" + impl_line + R"( "inputs": {"tile": "inputs.tile",
               "candidates": "inputs.candidates", "scores": "inputs.scores"}}}})";
}

nodes::Labeling run_selection(Registry& registry, PluginLoader& loader, const std::string& text, std::map<std::string, double>* stats) {
  Diagnostics d;
  auto p = load_pipeline_text(text, kPlugins, registry, loader, test_sources(), {}, d);
  if (!p) throw ValidationError("selection", d);
  nodes::Labeling labeling;
  ExecutorOptions options;
  options.on_tile_done = [&](const TileOutcome& t) {
    labeling = t.outputs.at("select.labeling").get<nodes::Labeling>();
    if (stats) *stats = t.report.nodes.back().stats;
  };
  Executor(*p).run({}, numbered_tiles(1), options);
  return labeling;
}

TEST(NearestViewPlugin, ChangingOnlyImplSwitchesToThePlugin) {
  Registry registry;
  add_first_candidate_select(registry);
  add_hand_made_inputs(registry);
  PluginLoader loader;
  const nodes::Labeling first = run_selection(registry, loader, selection_pipeline(""), nullptr);
  EXPECT_EQ(first.face_view, (std::vector<std::int32_t>{0, 0, 0, nodes::kNoView}));

  std::map<std::string, double> stats;
  const nodes::Labeling nearest = run_selection(registry, loader, selection_pipeline(R"("impl": "nearest_view",)"), &stats);
  // Face 2 ties at 0.7: the lower view index wins.
  EXPECT_EQ(nearest.face_view, (std::vector<std::int32_t>{1, 1, 0, nodes::kNoView}));
  EXPECT_EQ(nearest.patches, 2u);  // {0,1} with view 1, {2} with view 0
  EXPECT_EQ(nearest.untextured_faces, 1u);
  EXPECT_EQ(nearest.energy, 0);
  EXPECT_EQ(stats.at("mrf"), 0);
  EXPECT_EQ(stats.at("patches"), 2);
}

TEST(NearestViewPlugin, RegistersAsANonDefaultImplementation) {
  Registry registry;
  add_first_candidate_select(registry);
  PluginLoader loader;
  loader.load(kPlugins / "nearest_view.so", registry);
  ASSERT_NE(registry.find("GraphCutSelect", "nearest_view"), nullptr);
  EXPECT_EQ(registry.find("GraphCutSelect")->impl, "first_candidate");
  ASSERT_EQ(loader.loaded().size(), 1u);
  EXPECT_EQ(loader.loaded()[0].name, "nearest_view");
}

}  // namespace
}  // namespace utx::graph::test
