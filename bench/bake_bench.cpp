// Bake alone on a synthetic tile: a wavy surface of nx * ny * 2 faces seen by four 3000 x 2000
// photos, cut into texture patches of irregular sizes. Counters report the atlas fill, the page
// count and the split of the time between charting, packing, sampling and writing.
//
//   build/<dir>/bin/utexgen_bake_bench --benchmark_filter=Bake/400   (240k faces)

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include <benchmark/benchmark.h>

#include "graph/interrupter.h"
#include "nodes/bake/bake_tile.h"
#include "scene/image_write.h"

namespace utx {
namespace {

constexpr int kPhotoWidth = 3000, kPhotoHeight = 2000;
constexpr double kFocal = 2500;

Eigen::Vector3f surface_colour(double x, double y) {
  return Eigen::Vector3f(static_cast<float>(0.4 + 0.3 * std::sin(3.1 * x) * std::cos(2.3 * y)),
                         static_cast<float>(0.4 + 0.25 * std::sin(7.0 * x + 1.0)),
                         static_cast<float>(0.35 + 0.2 * std::cos(5.0 * y)));
}

float height_at(double x, double y) { return static_cast<float>(10.0 + 0.3 * std::sin(1.7 * x) * std::cos(1.3 * y)); }

struct SyntheticTile {
  std::filesystem::path root;
  nodes::SceneContext scene;
  nodes::TileInput tile;
  nodes::Labeling labeling;
  nodes::TexturePatches patches;
};

scene::Camera make_camera(double cx, double cy) {
  scene::Intrinsics k;
  k.width = kPhotoWidth;
  k.height = kPhotoHeight;
  k.fx = k.fy = kFocal;
  k.cx = kPhotoWidth / 2.0;
  k.cy = kPhotoHeight / 2.0;
  return scene::Camera(k, Eigen::Matrix3d::Identity(), -Eigen::Vector3d(cx, cy, 0));
}

// Photos are rendered against the mean plane z = 10: the colours need not be exact for timing.
void render_photo(const scene::Camera& camera, const std::filesystem::path& path) {
  std::vector<float> pixels(static_cast<std::size_t>(kPhotoWidth) * kPhotoHeight * 3);
  for (int j = 0; j < kPhotoHeight; ++j)
    for (int i = 0; i < kPhotoWidth; ++i) {
      const Eigen::Vector3d d = camera.unproject_direction({i + 0.5, j + 0.5});
      const Eigen::Vector3d p = camera.center() + (10.0 / d.z()) * d;
      const Eigen::Vector3f c = surface_colour(p.x(), p.y());
      std::copy(c.data(), c.data() + 3, &pixels[(static_cast<std::size_t>(j) * kPhotoWidth + i) * 3]);
    }
  scene::write_image(path, kPhotoWidth, kPhotoHeight, 3, pixels, scene::Encoding::Srgb8);
}

std::unique_ptr<SyntheticTile> make_tile(int nx, int ny) {
  auto t = std::make_unique<SyntheticTile>();
  t->root = std::filesystem::temp_directory_path() / "utexgen_bake_bench";
  std::filesystem::create_directories(t->root);
  auto sc = std::make_shared<scene::Scene>();
  const double offsets[4][2] = {{-0.4, -0.3}, {0.4, -0.3}, {-0.4, 0.3}, {0.4, 0.3}};
  for (int v = 0; v < 4; ++v) {
    scene::View view;
    view.name = "photo" + std::to_string(v) + ".png";
    view.image_path = t->root / view.name;
    view.camera = make_camera(offsets[v][0], offsets[v][1]);
    if (!std::filesystem::exists(view.image_path)) render_photo(view.camera, view.image_path);
    sc->views.push_back(view);
  }
  t->scene = {sc, std::make_shared<scene::ImageStore>(), t->root};

  // The surface spans x in [-5, 5], y in [-3.5, 3.5]: about 2500 x 1750 pixels in every photo.
  auto mesh = std::make_shared<scene::TriangleMesh>();
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = -5.0 + 10.0 * i / nx, y = -3.5 + 7.0 * j / ny;
      mesh->vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), height_at(x, y));
    }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  // Patches: rectangular blocks of 4 to 18 quads a side (bands of rows, each cut into columns of
  // its own widths), each from one photo.
  std::vector<int> band_of_row(static_cast<std::size_t>(ny));
  for (int j = 0, band = 0; j < ny; ++band)
    for (int k = 0; k < 4 + (band * 7) % 15 && j < ny; ++k) band_of_row[static_cast<std::size_t>(j++)] = band;
  const auto column_block = [](int band, int i) {
    int block = 0;
    for (int start = 0;; ++block) {
      start += 4 + (band * 5 + block * 3) % 15;
      if (i < start) return block;
    }
  };
  std::map<std::pair<int, int>, std::uint32_t> patch_of_block;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int bj = band_of_row[static_cast<std::size_t>(j)], bi = column_block(bj, i);
      const auto [it, added] = patch_of_block.emplace(std::make_pair(bi, bj), static_cast<std::uint32_t>(t->patches.patches.size()));
      if (added) {
        t->patches.patches.emplace_back();
        t->patches.patches.back().view = static_cast<int>((bi * 7 + bj * 13) % 4);
      }
      for (int k = 0; k < 2; ++k) {
        const auto face = static_cast<std::uint32_t>(mesh->faces.size());
        mesh->faces.push_back(k == 0 ? scene::Face{at(i, j), at(i + 1, j), at(i + 1, j + 1)}
                                     : scene::Face{at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        t->patches.patches[it->second].faces.push_back(face);
        t->patches.face_patch.push_back(it->second);
        t->labeling.face_view.push_back(t->patches.patches[it->second].view);
      }
    }
  for (auto& patch : t->patches.patches) {
    for (auto f : patch.faces)
      for (auto v : mesh->faces[f]) patch.vertices.push_back(v);
    std::sort(patch.vertices.begin(), patch.vertices.end());
    patch.vertices.erase(std::unique(patch.vertices.begin(), patch.vertices.end()), patch.vertices.end());
    patch.boundary.assign(patch.vertices.size(), 0);
    for (auto v : patch.vertices)
      patch.adjustment.push_back(Eigen::Vector3f(0.02f * mesh->vertices[v].x(), 0.0f, -0.01f));
  }
  t->patches.adjustments_complete = true;
  t->tile.id = "bench";
  t->tile.mesh = mesh;
  t->tile.output_dir = t->root / "tiles" / "bench";
  return t;
}

void BM_Bake(benchmark::State& state) {
  const int nx = static_cast<int>(state.range(0));
  const auto tile = make_tile(nx, nx * 7 / 10);
  nodes::bake::BakeOptions options;
  nodes::BakedTile result;
  for (auto _ : state) {
    result = nodes::bake::bake_tile(tile->scene, tile->tile, tile->labeling, tile->patches, options,
                                    graph::no_interrupter());
  }
  state.counters["faces"] = static_cast<double>(result.faces);
  state.counters["charts"] = static_cast<double>(result.charts);
  state.counters["pages"] = static_cast<double>(result.pages);
  state.counters["Mtexels"] = result.page_texels / 1e6;
  state.counters["atlas_fill"] = result.atlas_fill;
  state.counters["covered_fill"] = result.covered_fill;
  state.counters["chart_s"] = result.chart_seconds;
  state.counters["pack_s"] = result.pack_seconds;
  state.counters["sample_s"] = result.sample_seconds;
  state.counters["write_s"] = result.write_seconds;
}
BENCHMARK(BM_Bake)->Name("Bake")->Arg(160)->Arg(400)->Arg(600)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace
}  // namespace utx

BENCHMARK_MAIN();
