// Seam and fidelity comparison of the VertexAdjust implementations on a hand-made two-tile scene:
// a painted ground plane photographed by 6 cameras whose exposures differ (gain and offset per
// photo, averaging to the true colours), cut into two tiles that share the border x = 4. Each tile
// is processed alone, as in a tiled run. Prints, per implementation:
//   tile_seam   mean |colour in tile A - colour in tile B| at the shared border vertices
//   patch_seam  measure_patch_seams() over both tiles (mean colour difference across patch edges)
//   psnr        of the adjusted colours (photo window + adjustment) at vertices and face centres
//               against the true paint, in dB (peak 1, linear RGB)
// Usage: utexgen_colour_seams   (no arguments; writes its photos to a temporary folder)

#include <cmath>
#include <cstdio>

#include "graph/harness.h"
#include "graph/registry.h"
#include "nodes/common/labeling.h"
#include "nodes/common/seam_measure.h"
#include "nodes/common/window_sampler.h"
#include "nodes/mvc_interpolate/register.h"
#include "nodes/vertex_adjust/register.h"
#include "nodes/vertex_adjust/testing/colour_test_scene.h"

namespace {

using namespace utx;
using namespace utx::nodes;

constexpr int kViews = 6;

Eigen::Vector3f paint(double x, double y) {
  return {static_cast<float>(0.45 + 0.2 * std::sin(1.3 * x) * std::cos(0.7 * y)),
          static_cast<float>(0.4 + 0.15 * std::cos(0.9 * x + 0.4 * y)),
          static_cast<float>(0.35 + 0.1 * std::sin(2.1 * y))};
}

struct Exposure {
  float gain;
  Eigen::Vector3f offset;
};

// Gains average to 1 and offsets to 0, so the mean over all photos is the true paint.
const Exposure kExposures[kViews] = {
    {1.10f, {0.04f, 0.02f, -0.03f}}, {0.90f, {-0.05f, 0.01f, 0.02f}}, {1.05f, {0.02f, -0.04f, 0.01f}},
    {0.95f, {-0.03f, 0.03f, 0.03f}}, {1.08f, {0.01f, -0.02f, -0.04f}}, {0.92f, {0.01f, 0.00f, 0.01f}}};

struct Tile {
  TileInput input;
  Labeling labeling;
  Candidates candidates;
};

// Each face takes the camera whose ground point is nearest to the face centre.
Labeling nearest_camera_labeling(const scene::TriangleMesh& mesh, const scene::Scene& scene) {
  Labeling labeling;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d c = mesh.face_centroid(f);
    int best = 0;
    double best_distance = 1e300;
    for (int k = 0; k < kViews; ++k) {
      const double d = (scene.views[k].camera.center().head<2>() - c.head<2>()).squaredNorm();
      if (d < best_distance) best_distance = d, best = k;
    }
    labeling.face_view.push_back(best);
  }
  return labeling;
}

TexturePatches run_impl(const graph::Registry& registry, const std::string& impl, const SceneContext& context,
                        const Tile& tile) {
  graph::NodeHarness adjust(registry, "VertexAdjust", impl);
  adjust.input("scene", context).input("tile", tile.input).input("candidates", tile.candidates);
  adjust.input("labeling", tile.labeling).run();
  graph::NodeHarness mvc(registry, "MVCInterpolate");
  mvc.input("scene", context).input("tile", tile.input).input("patches", adjust.output_packet("patches")).run();
  return mvc.output<TexturePatches>("patches");
}

// Adjusted colour of a tile vertex: mean over the patches holding it of photo window + adjustment.
Eigen::Vector3f vertex_colour(const scene::Scene& scene, const scene::ImageStore& images,
                              const scene::TriangleMesh& mesh, const TexturePatches& patches, std::uint32_t v) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  int count = 0;
  for (const auto& patch : patches.patches) {
    const auto i = patch.local_index(v);
    if (i < 0) continue;
    const WindowRequest request{static_cast<std::uint32_t>(patch.view), mesh.vertices[v].cast<double>()};
    const auto sample = sample_windows(scene, images, std::span(&request, 1), 5)[0];
    sum += sample.mean + patch.adjustment[static_cast<std::size_t>(i)];
    ++count;
  }
  return count ? Eigen::Vector3f(sum / count) : Eigen::Vector3f::Zero();
}

// Squared error sum and count against the truth view, at every (patch, vertex) and face centre.
void accumulate_error(const scene::Scene& scene, const scene::ImageStore& images, const scene::TriangleMesh& mesh,
                      const TexturePatches& patches, std::uint32_t truth_view, double& squared, std::size_t& count) {
  std::vector<WindowRequest> requests;
  std::vector<Eigen::Vector3f> adjustment;
  for (const auto& patch : patches.patches) {
    for (std::size_t i = 0; i < patch.vertices.size(); ++i) {
      requests.push_back({static_cast<std::uint32_t>(patch.view), mesh.vertices[patch.vertices[i]].cast<double>()});
      adjustment.push_back(patch.adjustment[i]);
    }
    for (std::uint32_t f : patch.faces) {
      Eigen::Vector3f a = Eigen::Vector3f::Zero();
      for (std::uint32_t v : mesh.faces[f]) a += patch.adjustment[static_cast<std::size_t>(patch.local_index(v))];
      requests.push_back({static_cast<std::uint32_t>(patch.view), mesh.face_centroid(f)});
      adjustment.push_back(a / 3.0f);
    }
  }
  std::vector<WindowRequest> truth_requests = requests;
  for (auto& r : truth_requests) r.view = truth_view;
  const auto photo = sample_windows(scene, images, requests, 5);
  const auto truth = sample_windows(scene, images, truth_requests, 5);
  for (std::size_t k = 0; k < requests.size(); ++k) {
    if (!photo[k].valid || !truth[k].valid) continue;
    squared += (photo[k].mean + adjustment[k] - truth[k].mean).cast<double>().squaredNorm() / 3.0;
    ++count;
  }
}

}  // namespace

int main() {
  testing::TempDir dir("utx_colour_seams");
  std::vector<scene::Camera> cameras;
  std::vector<testing::PixelColour> photos;
  for (int k = 0; k < kViews; ++k) {
    cameras.push_back(testing::down_camera(640, 480, 400.0, {1.0 + 1.2 * k, 2.0 + 0.3 * std::sin(k), 6.0}));
    const Exposure e = kExposures[k];
    photos.push_back(testing::photo_of_plane(cameras.back(), [e](double x, double y) {
      return Eigen::Vector3f(e.gain * paint(x, y) + e.offset);
    }));
  }
  cameras.push_back(cameras[3]);  // the truth view: the same camera, photographing the true paint
  photos.push_back(testing::photo_of_plane(cameras.back(), paint));
  auto scene = testing::make_scene(dir.path(), cameras, photos);
  const SceneContext context = testing::scene_context(scene);
  const std::uint32_t truth_view = kViews;

  std::vector<std::uint32_t> all_views;
  for (int k = 0; k < kViews; ++k) all_views.push_back(static_cast<std::uint32_t>(k));
  Tile tiles[2];
  for (int t = 0; t < 2; ++t) {
    scene::TriangleMesh mesh = testing::grid_mesh(16, 16, 0.25, {4.0 * t, 0.0});
    tiles[t].labeling = nearest_camera_labeling(mesh, *scene);
    tiles[t].candidates = testing::all_see(mesh, all_views);
    tiles[t].input = testing::tile_input(t == 0 ? "a" : "b", std::move(mesh), *scene);
  }
  graph::Registry registry;
  register_vertex_adjust(registry);
  register_mvc_interpolate(registry);

  std::printf("%-18s %12s %12s %10s\n", "impl", "tile_seam", "patch_seam", "psnr_dB");
  for (const std::string impl : {"none", "tile_leveling", "global_reference"}) {
    TexturePatches result[2] = {run_impl(registry, impl, context, tiles[0]), run_impl(registry, impl, context, tiles[1])};
    const auto& mesh_a = *tiles[0].input.mesh;
    const auto& mesh_b = *tiles[1].input.mesh;
    double jump = 0;
    int border = 0;
    for (int j = 0; j <= 16; ++j) {
      const std::uint32_t in_a = static_cast<std::uint32_t>(j * 17 + 16), in_b = static_cast<std::uint32_t>(j * 17);
      jump += (vertex_colour(*scene, *context.images, mesh_a, result[0], in_a) -
               vertex_colour(*scene, *context.images, mesh_b, result[1], in_b)).norm();
      ++border;
    }
    double patch_seam = 0;
    std::size_t seam_samples = 0, count = 0;
    double squared = 0;
    for (int t = 0; t < 2; ++t) {
      const PatchSeamMeasure m = measure_patch_seams(*scene, *context.images, *tiles[t].input.mesh, result[t]);
      patch_seam += m.mean_difference * static_cast<double>(m.samples);
      seam_samples += m.samples;
      accumulate_error(*scene, *context.images, *tiles[t].input.mesh, result[t], truth_view, squared, count);
    }
    const double psnr = 10.0 * std::log10(1.0 / (squared / static_cast<double>(count)));
    std::printf("%-18s %12.5f %12.5f %10.2f\n", impl.c_str(), jump / border,
                patch_seam / static_cast<double>(seam_samples), psnr);
  }
  return 0;
}
