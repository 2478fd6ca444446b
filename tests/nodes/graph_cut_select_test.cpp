// GraphCutSelect on hand-made MRFs: a grid of faces, candidates and scores filled by hand, energies
// checked against an independent brute force.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "graph/harness.h"
#include "graph/registry.h"
#include "graph/testing/recording_interrupter.h"
#include "nodes/common/candidates.h"
#include "nodes/common/labeling.h"
#include "nodes/common/photo_scores.h"
#include "nodes/common/run_inputs.h"
#include "nodes/graph_cut_select/alpha_expansion.h"
#include "nodes/graph_cut_select/max_flow.h"
#include "nodes/graph_cut_select/register.h"

namespace utx::nodes {
namespace {

// A cols x rows grid of unit squares, each split into two triangles: faces 2q and 2q+1 of square q.
std::shared_ptr<scene::TriangleMesh> grid_mesh(int cols, int rows) {
  auto mesh = std::make_shared<scene::TriangleMesh>();
  for (int y = 0; y <= rows; ++y)
    for (int x = 0; x <= cols; ++x) mesh->vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
  auto id = [cols](int x, int y) { return static_cast<std::uint32_t>(y * (cols + 1) + x); };
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      mesh->faces.push_back({id(x, y), id(x + 1, y), id(x + 1, y + 1)});
      mesh->faces.push_back({id(x, y), id(x + 1, y + 1), id(x, y + 1)});
    }
  return mesh;
}

// Edge-adjacent face pairs of grid_mesh, derived from the grid's structure (not from the mesh).
std::vector<std::pair<int, int>> grid_neighbours(int cols, int rows) {
  std::vector<std::pair<int, int>> pairs;
  auto lower = [cols](int x, int y) { return 2 * (y * cols + x); };  // triangle below the diagonal
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      const int a = lower(x, y), b = a + 1;
      pairs.emplace_back(a, b);                                // the diagonal
      if (x + 1 < cols) pairs.emplace_back(a, lower(x + 1, y) + 1);  // right edge of a
      if (y + 1 < rows) pairs.emplace_back(b, lower(x, y + 1));      // top edge of b
    }
  return pairs;
}

struct Problem {
  Candidates candidates;
  PhotoScores scores;
};

// quality[f][k] for views 0..K-1; negative means "not a candidate".
Problem make_problem(const std::vector<std::vector<float>>& quality, const std::vector<std::vector<int>>& outliers = {}) {
  Problem p;
  p.candidates.face_offsets.push_back(0);
  for (std::size_t f = 0; f < quality.size(); ++f) {
    for (std::size_t v = 0; v < quality[f].size(); ++v) {
      if (quality[f][v] < 0) continue;
      p.candidates.entries.push_back({static_cast<std::uint32_t>(v), PairStatus::Visible, 1, 1, 1});
      p.scores.quality.push_back(quality[f][v]);
      p.scores.mean_color.emplace_back(0.5f, 0.5f, 0.5f);
      bool is_outlier = false;
      if (!outliers.empty())
        for (int o : outliers[f]) is_outlier |= (o == static_cast<int>(v));
      p.scores.outlier.push_back(is_outlier ? 1 : 0);
    }
    p.candidates.face_offsets.push_back(static_cast<std::uint32_t>(p.candidates.entries.size()));
  }
  return p;
}

class GraphCutSelectTest : public ::testing::Test {
 protected:
  void SetUp() override { register_graph_cut_select(registry_); }

  Labeling run(const std::string& impl, std::shared_ptr<scene::TriangleMesh> mesh, const Problem& p, double potts,
               std::map<std::string, double>* stats = nullptr) {
    graph::NodeHarness h(registry_, "GraphCutSelect", impl);
    TileInput tile;
    tile.id = "t";
    tile.mesh = std::move(mesh);
    h.param("potts_weight", potts).param("normalization", "face_max");
    h.input("tile", tile).input("candidates", p.candidates).input("scores", p.scores).run();
    if (stats) *stats = h.stats();
    return h.output<Labeling>("labeling");
  }

  graph::Registry registry_;
};

// The energy the node minimises, written out independently: cost 1 - q / (best q of the face),
// plus potts per adjacent pair with different views.
double brute_force_energy(const std::vector<std::vector<float>>& quality, const std::vector<std::pair<int, int>>& pairs,
                          double potts, const std::vector<int>& label) {
  double e = 0;
  for (std::size_t f = 0; f < quality.size(); ++f) {
    float best = 0;
    for (float q : quality[f]) best = std::max(best, q);
    e += 1.0 - quality[f][label[f]] / best;
  }
  for (const auto& [a, b] : pairs) e += label[a] != label[b] ? potts : 0;
  return e;
}

TEST_F(GraphCutSelectTest, TwoLabelProblemsAreSolvedToTheBruteForceOptimum) {
  const int cols = 4, rows = 2;  // 16 faces: 65536 labelings
  const auto mesh = grid_mesh(cols, rows);
  const auto pairs = grid_neighbours(cols, rows);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> q(0.1f, 1.0f);
  int instances_with_seams = 0;
  for (int instance = 0; instance < 6; ++instance) {
    std::vector<std::vector<float>> quality(16, std::vector<float>(2));
    for (auto& f : quality)
      for (auto& v : f) v = q(rng);
    const double potts = 0.15 + 0.05 * instance;
    double optimum = std::numeric_limits<double>::infinity();
    std::vector<int> label(16);
    for (int bits = 0; bits < (1 << 16); ++bits) {
      for (int f = 0; f < 16; ++f) label[f] = (bits >> f) & 1;
      optimum = std::min(optimum, brute_force_energy(quality, pairs, potts, label));
    }
    const Labeling l = run("alpha_expansion", mesh, make_problem(quality), potts);
    std::vector<int> got(l.face_view.begin(), l.face_view.end());
    // Costs are fixed point (1e-4 units): allow the rounding of 16 data terms.
    EXPECT_NEAR(brute_force_energy(quality, pairs, potts, got), optimum, 16 * 1e-4) << "instance " << instance;
    EXPECT_NEAR(l.energy, optimum, 16 * 1e-4) << "instance " << instance;
    instances_with_seams += l.patches > 1 ? 1 : 0;
  }
  EXPECT_GT(instances_with_seams, 0);  // not all trivially one patch
}

TEST_F(GraphCutSelectTest, SmoothnessRemovesANoisyFaceThatBestViewKeeps) {
  // 3 x 1 squares = 6 faces, all preferring view 0 except face 3 which slightly prefers view 1.
  const auto mesh = grid_mesh(3, 1);
  std::vector<std::vector<float>> quality(6, {1.0f, 0.5f});
  quality[3] = {0.9f, 1.0f};
  const Problem p = make_problem(quality);
  const Labeling best = run("best_view", mesh, p, 1.0);
  const Labeling graph_cut = run("alpha_expansion", mesh, p, 1.0);
  EXPECT_EQ(best.face_view, (std::vector<std::int32_t>{0, 0, 0, 1, 0, 0}));
  // The strip's faces form the chain 1-0-3-2-5-4 (diagonals and vertical edges): face 3 cuts it.
  EXPECT_EQ(best.patches, 3u);
  EXPECT_NEAR(best.energy, 2.0, 1e-4);
  // Switching face 3 to view 0 costs 0.1 of data and saves its two seams.
  EXPECT_EQ(graph_cut.face_view, std::vector<std::int32_t>(6, 0));
  EXPECT_EQ(graph_cut.patches, 1u);
  EXPECT_NEAR(graph_cut.energy, 0.1, 1e-4);
}

// Qualities uniform in [0, 1) for every (face, view): a noisy problem with no clear best view.
std::vector<std::vector<float>> random_qualities(int faces, int views, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> q(0.0f, 1.0f);
  std::vector<std::vector<float>> quality(static_cast<std::size_t>(faces),
                                          std::vector<float>(static_cast<std::size_t>(views)));
  for (auto& f : quality)
    for (auto& v : f) v = q(rng);
  return quality;
}

TEST_F(GraphCutSelectTest, AlphaExpansionBeatsIcmAndBestViewOnNoisyData) {
  const int cols = 12, rows = 12;
  const auto mesh = grid_mesh(cols, rows);
  const std::vector<std::vector<float>> quality = random_qualities(2 * cols * rows, 6, 3);
  const Problem p = make_problem(quality);
  const Labeling best = run("best_view", mesh, p, 0.5);
  const Labeling icm = run("icm", mesh, p, 0.5);
  const Labeling ae = run("alpha_expansion", mesh, p, 0.5);
  EXPECT_LT(icm.energy, best.energy);
  EXPECT_LT(ae.energy, icm.energy);
  EXPECT_LT(ae.patches, best.patches);
  const auto pairs = grid_neighbours(cols, rows);
  std::vector<int> got(ae.face_view.begin(), ae.face_view.end());
  EXPECT_NEAR(brute_force_energy(quality, pairs, 0.5, got), ae.energy, quality.size() * 1e-4);
}

// The MRF of a cols x rows grid with random qualities for `views` views, at this Potts weight.
SelectionProblem random_grid_problem(int cols, int rows, int views, unsigned seed, double potts_weight) {
  const auto mesh = grid_mesh(cols, rows);
  const Problem p = make_problem(random_qualities(2 * cols * rows, views, seed));
  return build_selection_problem(*mesh, p.candidates, p.scores, SelectionOptions{potts_weight});
}

TEST(AlphaExpansionTest, StopsWithCancelledAtTheCheckThatSaysSo) {
  const SelectionProblem problem = random_grid_problem(12, 12, 6, 5, 0.5);
  const std::vector<std::int32_t> initial = best_view_labeling(problem);

  const graph::testing::RecordingInterrupter never;
  const ExpansionResult full = alpha_expansion(problem, initial, ExpansionOptions{}, never);
  // Every view is expanded at least once in the first cycle, each after a check.
  ASSERT_GE(never.checks(), 6u);
  EXPECT_TRUE(never.reports().empty());
  EXPECT_EQ(alpha_expansion(problem, initial, ExpansionOptions{}, graph::no_interrupter()).face_view, full.face_view);

  const graph::testing::RecordingInterrupter at_fourth(4);
  EXPECT_THROW(alpha_expansion(problem, initial, ExpansionOptions{}, at_fourth), graph::Cancelled);
  EXPECT_EQ(at_fourth.checks(), 4u);
}

// The cycles stop after the first one whose gain is at most min_cycle_gain of the energy before it:
// the energies after each cycle come from runs capped at that many cycles, which the tolerance
// must then reproduce exactly.
TEST(AlphaExpansionTest, StopsAfterTheFirstCycleWhoseGainIsBelowTheTolerance) {
  const SelectionProblem problem = random_grid_problem(24, 24, 8, 11, 0.3);
  const std::vector<std::int32_t> initial = best_view_labeling(problem);
  auto run_capped = [&](int cycles, double gain) {
    ExpansionOptions o;
    o.max_cycles = cycles;
    o.min_cycle_gain = gain;
    return alpha_expansion(problem, initial, o, graph::no_interrupter());
  };
  const ExpansionResult until_no_decrease = run_capped(1000, 0.0);
  ASSERT_GE(until_no_decrease.cycles, 3) << "the scene must need several cycles";
  std::vector<double> gain_of_cycle;  // relative gain of cycle k + 1
  Cost before = energy(problem, initial);
  for (int k = 1; k < until_no_decrease.cycles; ++k) {
    const Cost after = run_capped(k, 0.0).energy;
    gain_of_cycle.push_back(static_cast<double>(before - after) / static_cast<double>(before));
    before = after;
  }
  ASSERT_GT(gain_of_cycle[0], gain_of_cycle[1]);
  const double tolerance = 0.5 * (gain_of_cycle[0] + gain_of_cycle[1]);
  const ExpansionResult stopped = run_capped(1000, tolerance);
  EXPECT_EQ(stopped.cycles, 2);
  EXPECT_EQ(stopped.face_view, run_capped(2, 0.0).face_view);
  EXPECT_GE(stopped.energy, until_no_decrease.energy);
  EXPECT_EQ(run_capped(1000, 1.0).cycles, 1);
}

TEST_F(GraphCutSelectTest, FaceWithoutCandidatesStaysUntextured) {
  const auto mesh = grid_mesh(2, 1);
  std::vector<std::vector<float>> quality(4, {1.0f, 0.2f});
  quality[1] = {-1.0f, -1.0f};
  std::map<std::string, double> stats;
  const Labeling l = run("alpha_expansion", mesh, make_problem(quality), 1.0, &stats);
  EXPECT_EQ(l.face_view, (std::vector<std::int32_t>{0, kNoView, 0, 0}));
  EXPECT_EQ(l.untextured_faces, 1u);
  EXPECT_EQ(stats.at("untextured_faces"), 1);
  EXPECT_EQ(stats.at("faces_without_candidates"), 1);
  EXPECT_EQ(l.patches, 1u);
}

TEST_F(GraphCutSelectTest, OutlierViewIsNeverChosenEvenWithTheBestQuality) {
  const auto mesh = grid_mesh(2, 1);
  // View 1 is sharpest for every face but an outlier (a car) for face 2; its two neighbours pull
  // towards view 1 (two seams cost 0.6, less than the 0.9 of data cost it would save), yet face 2
  // must take view 0.
  std::vector<std::vector<float>> quality(4, {0.1f, 1.0f});
  const Labeling l = run("alpha_expansion", mesh, make_problem(quality, {{}, {}, {1}, {}}), 0.3);
  EXPECT_EQ(l.face_view, (std::vector<std::int32_t>{1, 1, 0, 1}));
}

TEST_F(GraphCutSelectTest, FaceWhoseCandidatesAreAllOutliersStaysUntextured) {
  const auto mesh = grid_mesh(1, 1);
  std::map<std::string, double> stats;
  const Labeling l = run("alpha_expansion", mesh, make_problem({{1.0f, 1.0f}, {1.0f, 0.5f}}, {{0, 1}, {}}), 1.0, &stats);
  EXPECT_EQ(l.face_view, (std::vector<std::int32_t>{kNoView, 0}));
  EXPECT_EQ(stats.at("faces_all_rejected"), 1);
}

TEST_F(GraphCutSelectTest, MismatchedScoresAreReportedNotMisread) {
  const auto mesh = grid_mesh(1, 1);
  Problem p = make_problem({{1.0f, 1.0f}, {1.0f, 0.5f}});
  p.scores.quality.pop_back();
  try {
    run("alpha_expansion", mesh, p, 1.0);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 qualities"), std::string::npos) << e.what();
  }
}

// The max-flow of alpha_expansion against brute force on random small cuts: the cut it returns is
// optimal and has the smallest source side (the one every max flow gives, hence reproducible).
TEST(MaxFlowTest, MinimumCutMatchesBruteForceAndHasTheMinimalSourceSide) {
  std::mt19937 rng(7);
  MaxFlow flow;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 9);
    std::vector<std::int64_t> cost0(n), cost1(n);
    std::vector<std::tuple<int, int, std::int64_t>> arcs;
    flow.reset(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      cost0[i] = rng() % 6;
      cost1[i] = rng() % 6;
      flow.set_terminal(static_cast<std::size_t>(i), cost0[i], cost1[i]);
    }
    for (int k = static_cast<int>(rng() % 20); k > 0; --k) {
      const int a = static_cast<int>(rng() % n), b = static_cast<int>(rng() % n);
      if (a == b) continue;
      const std::int64_t c = 1 + rng() % 5;
      arcs.emplace_back(a, b, c);
      flow.add_edge(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), c);
    }
    flow.solve();
    auto cut = [&](unsigned x) {  // bit i set: node i on the sink side
      std::int64_t s = 0;
      for (int i = 0; i < n; ++i) s += (x >> i & 1) ? cost1[i] : cost0[i];
      for (const auto& [a, b, c] : arcs)
        if (!(x >> a & 1) && (x >> b & 1)) s += c;
      return s;
    };
    unsigned got = 0;
    for (int i = 0; i < n; ++i)
      if (!flow.in_source_set(static_cast<std::size_t>(i))) got |= 1u << i;
    std::int64_t best = cut(0);
    for (unsigned x = 1; x < (1u << n); ++x) best = std::min(best, cut(x));
    ASSERT_EQ(cut(got), best) << "trial " << trial;
    for (unsigned x = 0; x < (1u << n); ++x)
      if (cut(x) == best) {
        ASSERT_EQ(x & ~got, 0u) << "trial " << trial << ": a smaller source side is optimal";
      }
  }
}

// Residuals are kept in 32 bits: a capacity that could overflow them is refused, not wrapped.
TEST(MaxFlowTest, RefusesACapacityItsResidualsCannotHold) {
  MaxFlow flow;
  flow.reset(2);
  flow.add_edge(0, 1, MaxFlow::kMaxCapacity);
  EXPECT_THROW(flow.add_edge(0, 1, MaxFlow::kMaxCapacity + 1), std::invalid_argument);
  EXPECT_THROW(flow.add_edge(1, 0, -1), std::invalid_argument);
}

}  // namespace
}  // namespace utx::nodes
