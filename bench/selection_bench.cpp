// View selection on synthetic scenes with moving objects (bench/selection_synthetic_scene.h):
// speed of PhotoConsistency and GraphCutSelect per million face-view pairs, and what the MRF and
// the outlier test buy: occluder rate, energies and patch counts of each GraphCutSelect impl.
//
//   utexgen_selection_bench --benchmark_counters_tabular=true

#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include "bench/selection_synthetic_scene.h"
#include "graph/harness.h"
#include "graph/registry.h"
#include "nodes/common/labeling.h"
#include "nodes/common/photo_scores.h"
#include "nodes/graph_cut_select/register.h"
#include "nodes/photo_consistency/register.h"

namespace {

using utx::bench::SyntheticScene;
using utx::bench::SyntheticSceneSpec;

const utx::graph::Registry& registry() {
  static const utx::graph::Registry r = [] {
    utx::graph::Registry reg;
    utx::nodes::register_photo_consistency(reg);
    utx::nodes::register_graph_cut_select(reg);
    return reg;
  }();
  return r;
}

SyntheticSceneSpec spec_of(int size) {
  SyntheticSceneSpec s;
  if (size == 0) return s;  // small: 7 200 faces, 16 photos of 320 x 240
  s.grid_squares = 250;     // medium: 125 000 faces, 36 photos of 800 x 600
  s.cameras_per_side = 6;
  s.image_width = 800;
  s.image_height = 600;
  return s;
}

const SyntheticScene& scene_of(int size) {
  static std::map<int, SyntheticScene> scenes;
  auto it = scenes.find(size);
  if (it == scenes.end()) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("utexgen_selection_bench_" + std::to_string(::getpid()) + "_" + std::to_string(size));
    it = scenes.emplace(size, utx::bench::make_synthetic_scene(spec_of(size), dir)).first;
  }
  return it->second;
}

utx::nodes::PhotoScores photo_scores(const SyntheticScene& s, bool outlier_test, std::map<std::string, double>* stats) {
  utx::graph::NodeHarness h(registry(), "PhotoConsistency");
  h.param("outlier_test", outlier_test);
  h.input("scene", s.scene).input("tile", s.tile).input("candidates", s.candidates).run();
  if (stats) *stats = h.stats();
  return h.output<utx::nodes::PhotoScores>("scores");
}

const utx::nodes::PhotoScores& cached_scores(int size, bool outlier_test) {
  static std::map<std::pair<int, bool>, utx::nodes::PhotoScores> cache;
  auto key = std::make_pair(size, outlier_test);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, photo_scores(scene_of(size), outlier_test, nullptr)).first;
  return it->second;
}

// Process CPU time (all threads): the machine this ran on is shared, so wall time overstates.
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Args: size (0 small, 1 medium), outlier test (0/1).
void BM_PhotoConsistency(benchmark::State& state) {
  const SyntheticScene& s = scene_of(static_cast<int>(state.range(0)));
  const bool outlier_test = state.range(1) != 0;
  double seconds = 0, cpu = 0;
  utx::nodes::PhotoScores scores;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    scores = photo_scores(s, outlier_test, nullptr);
    seconds += seconds_since(start);
    cpu += cpu_seconds() - cpu_start;
  }
  const double pairs = static_cast<double>(s.candidates.entries.size());
  std::size_t occluded = 0, caught = 0, wrongly_rejected = 0;
  for (std::size_t e = 0; e < s.occluded.size(); ++e) {
    occluded += s.occluded[e];
    caught += s.occluded[e] && scores.outlier[e];
    wrongly_rejected += !s.occluded[e] && scores.outlier[e];
  }
  state.counters["faces"] = static_cast<double>(s.tile.mesh->num_faces());
  state.counters["pairs"] = pairs;
  state.counters["s_per_Mpair"] = seconds / static_cast<double>(state.iterations()) / (pairs / 1e6);
  state.counters["cpu_s_per_Mpair"] = cpu / static_cast<double>(state.iterations()) / (pairs / 1e6);
  state.counters["occluded_pairs"] = static_cast<double>(occluded);
  state.counters["caught_pct"] = occluded ? 100.0 * caught / occluded : 0;
  state.counters["clean_rejected_pct"] = 100.0 * wrongly_rejected / (pairs - occluded);
}

// Args: size, outlier test, impl (0 alpha_expansion, 1 best_view, 2 icm).
void BM_GraphCutSelect(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const SyntheticScene& s = scene_of(size);
  const utx::nodes::PhotoScores& scores = cached_scores(size, state.range(1) != 0);
  const char* impls[] = {"alpha_expansion", "best_view", "icm"};
  const std::string impl = impls[state.range(2)];
  state.SetLabel(impl + (state.range(1) ? " +outlier test" : " -outlier test"));
  double seconds = 0, cpu = 0;
  utx::nodes::Labeling labeling;
  for (auto _ : state) {
    utx::graph::NodeHarness h(registry(), "GraphCutSelect", impl);
    h.input("tile", s.tile).input("candidates", s.candidates).input("scores", scores);
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    h.run();
    seconds += seconds_since(start);
    cpu += cpu_seconds() - cpu_start;
    labeling = h.output<utx::nodes::Labeling>("labeling");
  }
  // A face textured from a photo in which a moving object covers it.
  std::size_t textured = 0, from_occluded = 0;
  for (std::size_t f = 0; f < labeling.face_view.size(); ++f) {
    const std::int32_t v = labeling.face_view[f];
    if (v == utx::nodes::kNoView) continue;
    ++textured;
    for (std::size_t e = s.candidates.face_offsets[f]; e < s.candidates.face_offsets[f + 1]; ++e)
      if (static_cast<std::int32_t>(s.candidates.entries[e].view) == v) from_occluded += s.occluded[e];
  }
  const double pairs = static_cast<double>(s.candidates.entries.size());
  state.counters["pairs"] = pairs;
  state.counters["s_per_Mpair"] = seconds / static_cast<double>(state.iterations()) / (pairs / 1e6);
  state.counters["cpu_s_per_Mpair"] = cpu / static_cast<double>(state.iterations()) / (pairs / 1e6);
  state.counters["occluder_rate_pct"] = 100.0 * from_occluded / textured;
  state.counters["energy"] = labeling.energy;
  state.counters["patches"] = static_cast<double>(labeling.patches);
  state.counters["untextured"] = static_cast<double>(labeling.untextured_faces);
}

void selection_args(benchmark::internal::Benchmark* b) {
  for (int size = 0; size < 2; ++size)
    for (int outlier = 1; outlier >= 0; --outlier)
      for (int impl = 0; impl < 3; ++impl) b->Args({size, outlier, impl});
}

BENCHMARK(BM_PhotoConsistency)->Args({0, 1})->Args({0, 0})->Args({1, 1})->Args({1, 0})->Iterations(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GraphCutSelect)->Apply(selection_args)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
