// Speed of the colour nodes: mean-value interpolation of one large patch (its boundary grows with
// the grid: 4 N vertices), and the global-reference boundary adjustment of a tile with many patches.

#include <benchmark/benchmark.h>

#include "nodes/mvc_interpolate/mean_value_interpolation.h"
#include "nodes/vertex_adjust/global_reference.h"
#include "nodes/vertex_adjust/patch_builder.h"
#include "nodes/vertex_adjust/testing/colour_test_scene.h"
#include "scene/image_store.h"

namespace {

using namespace utx;
using namespace utx::nodes;

void BM_MeanValueInterpolation(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  scene::Scene scene;
  scene::View view;
  view.camera = testing::down_camera(4000, 3000, 2000.0, {0.5 * n, 0.5 * n, 1.5 * n});
  scene.views.push_back(view);
  const scene::TriangleMesh mesh = testing::grid_mesh(n, n, 1.0);
  Labeling labeling;
  labeling.face_view.assign(mesh.num_faces(), 0);
  TexturePatches patches = build_texture_patches(mesh, labeling, 1);
  auto& patch = patches.patches[0];
  for (std::size_t i = 0; i < patch.vertices.size(); ++i)
    if (patch.boundary[i]) patch.adjustment[i] = Eigen::Vector3f::Constant(static_cast<float>(i % 7) * 0.01f);
  std::size_t inner = 0;
  for (auto _ : state) {
    TexturePatches copy = patches;
    inner = interpolate_inner_adjustments(scene, mesh, copy).inner_vertices;
    benchmark::DoNotOptimize(copy.patches[0].adjustment.data());
  }
  state.counters["inner_vertices"] = static_cast<double>(inner);
  state.counters["boundary_vertices"] = 4.0 * n;
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(inner));
}
BENCHMARK(BM_MeanValueInterpolation)->Arg(64)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);

void BM_GlobalReferenceBoundaries(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  testing::TempDir dir("utx_colour_bench");
  std::vector<scene::Camera> cameras;
  std::vector<testing::PixelColour> photos;
  for (int k = 0; k < 8; ++k) {
    cameras.push_back(testing::down_camera(1024, 1024, 900.0, {0.5 * n + 0.1 * k, 0.5 * n - 0.1 * k, 1.2 * n}));
    photos.push_back(testing::photo_of_plane(cameras.back(), [k](double x, double y) {
      return Eigen::Vector3f(0.5f + 0.3f * std::sin(0.3 * x + k), 0.5f + 0.3f * std::cos(0.2 * y), 0.05f * k);
    }));
  }
  auto scene = testing::make_scene(dir.path(), cameras, photos);
  scene::ImageStore images;
  const scene::TriangleMesh mesh = testing::grid_mesh(n, n, 1.0);
  Labeling labeling;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const std::size_t i = (f / 2) % static_cast<std::size_t>(n), j = (f / 2) / static_cast<std::size_t>(n);
    labeling.face_view.push_back(static_cast<int>((i / 8 + 3 * (j / 8)) % 8));  // 8 x 8 quad patches
  }
  const Candidates candidates = testing::all_see(mesh, {0, 1, 2, 3, 4, 5, 6, 7});
  const TexturePatches patches = build_texture_patches(mesh, labeling, 8);
  std::size_t boundary = 0;
  for (auto _ : state) {
    TexturePatches copy = patches;
    boundary = adjust_boundaries_to_global_reference(*scene, images, mesh, candidates, GlobalReferenceOptions{}, copy).boundary_vertices;
  }
  state.counters["boundary_vertices"] = static_cast<double>(boundary);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(boundary));
}
BENCHMARK(BM_GlobalReferenceBoundaries)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
