// Visibility accuracy and speed on a synthetic scene, against exact ray casting on the full,
// untiled truth mesh (truth/mesh.ply):
//   visibility_eval SCENE_DIR [PRESET] [--depth-impl raster|embree] [--depth-resolution R]
// generates SCENE_DIR with `utexgen synth`'s generator when it holds no scene.json and PRESET is
// given. Runs DepthRender and SceneIndex (from scratch), then per tile CoarseVisibility
// depth_map + RayRefine (the default), tile_local and rays_only, and reports for each:
//   error rate  = candidate pairs that are truly occluded / candidate pairs
//   missed rate = truly visible pairs (passing the same geometric tests) that were rejected
// for the face-view pairs, and the same two rates for the per-vertex candidate sets,
// plus times, pair throughputs, SceneIndex memory and accuracy against exact rays, and peak RSS
// after the depth maps.

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>

#include "core/allocator_tuning.h"
#include "graph/harness.h"
#include "nodes/coarse_visibility/face_view_test.h"
#include "nodes/coarse_visibility/register.h"
#include "nodes/common/candidates.h"
#include "nodes/common/depth_maps.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/scene_index_packet.h"
#include "nodes/depth_render/register.h"
#include "nodes/ray_refine/register.h"
#include "nodes/scene_index/register.h"
#include "scene/raycaster.h"
#include "scene/scene.h"
#include "synth/generate.h"
#include "synth/preset.h"

namespace {

using namespace utx;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// Tile vertices are jittered copies of the truth surface (a few cm): truth hits this close to the
// face are the face's own surface, not an occluder.
constexpr float kTruthSkip = 0.5f;
constexpr double kCosLimit = 0.25881904510252074;  // cos 75°, the CoarseVisibility default

struct Tally {
  double pairs = 0, occluded_pairs = 0, visible_truth = 0, missed = 0, seconds = 0;
  void add(const Tally& o) {
    pairs += o.pairs, occluded_pairs += o.occluded_pairs, visible_truth += o.visible_truth, missed += o.missed,
        seconds += o.seconds;
  }
};

// The SceneIndex against exact ray casting (Embree) on the same geometry, all tile meshes at once:
// segments from every 16th face centroid of every tile to each of its views that sees the face
// within the angle limit, from the skip SegmentOcclusion uses (2 voxels over the cosine) to the
// camera. The index is conservative, so it should never miss; what it costs is false alarms.
struct IndexAccuracy {
  std::size_t segments = 0, both = 0, missed = 0, false_alarms = 0;
  std::vector<float> early_voxels;  // (exact - index) first-hit distance over the voxel size, where both hit
};

IndexAccuracy measure_index_accuracy(const scene::Scene& scene, const scene::SceneIndex& index) {
  scene::RayCaster exact;
  std::vector<scene::TriangleMesh> meshes;
  for (const scene::Tile& tile : scene.tiles) meshes.push_back(scene.load_tile_mesh(tile));
  for (const scene::TriangleMesh& mesh : meshes) exact.add_mesh(mesh);
  exact.commit();
  const float voxel = static_cast<float>(index.voxel_size());
  std::vector<IndexAccuracy> per_tile(scene.tiles.size());
  tbb::parallel_for(std::size_t{0}, scene.tiles.size(), [&](std::size_t t) {
    const scene::TriangleMesh& mesh = meshes[t];
    IndexAccuracy& acc = per_tile[t];
    for (std::size_t f = 0; f < mesh.num_faces(); f += 16) {
      const Eigen::Vector3d centroid = mesh.face_centroid(f), normal = mesh.face_normal(f);
      for (const std::size_t v : scene.tile_views(scene.tiles[t])) {
        const scene::Camera& camera = scene.views[v].camera;
        const Eigen::Vector3d to_camera = camera.center() - centroid;
        const double length = to_camera.norm(), cos_angle = normal.dot(to_camera) / length;
        Eigen::Vector2d pixel;
        if (!(cos_angle > kCosLimit) || !camera.project(centroid, pixel) || !camera.in_image(pixel)) continue;
        const Eigen::Vector3f origin = centroid.cast<float>(), direction = (to_camera / length).cast<float>();
        const float near = static_cast<float>(2.0 * voxel / cos_angle), far = static_cast<float>(length);
        if (!(near < far)) continue;
        const float exact_t = exact.intersect(origin, direction, near, far).t;
        const float index_t = index.first_hit(origin, direction, near, far);
        const bool exact_hit = std::isfinite(exact_t), index_hit = std::isfinite(index_t);
        ++acc.segments;
        if (exact_hit && index_hit) {
          ++acc.both;
          acc.early_voxels.push_back((exact_t - index_t) / voxel);
        }
        acc.missed += exact_hit && !index_hit;
        acc.false_alarms += !exact_hit && index_hit;
      }
    }
  });
  IndexAccuracy total;
  for (IndexAccuracy& a : per_tile) {
    total.segments += a.segments, total.both += a.both, total.missed += a.missed, total.false_alarms += a.false_alarms;
    total.early_voxels.insert(total.early_voxels.end(), a.early_voxels.begin(), a.early_voxels.end());
  }
  std::sort(total.early_voxels.begin(), total.early_voxels.end());
  return total;
}

float quantile(const std::vector<float>& sorted, double q) {
  return sorted.empty() ? 0.0f : sorted[static_cast<std::size_t>(q * (sorted.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  utx::core::tune_allocator_for_large_buffers();  // timed as `utexgen run` runs the nodes
  // Positional SCENE_DIR [PRESET]; DepthRender's impl and resolution may be changed for comparison.
  std::vector<std::string> positional;
  std::string depth_impl = "raster";
  double depth_resolution = 0.5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--depth-impl" && i + 1 < argc) depth_impl = argv[++i];
    else if (arg == "--depth-resolution" && i + 1 < argc) depth_resolution = std::atof(argv[++i]);
    else positional.push_back(arg);
  }
  if (positional.empty() || positional.size() > 2 || !(depth_resolution > 0)) {
    std::fprintf(stderr, "usage: %s SCENE_DIR [PRESET] [--depth-impl raster|embree] [--depth-resolution R]\n",
                 argv[0]);
    return 2;
  }
  const std::filesystem::path dir = positional[0];
  if (!std::filesystem::exists(dir / "scene.json")) {
    if (positional.size() < 2) {
      std::fprintf(stderr, "%s: no scene.json; give a preset to generate one\n", dir.c_str());
      return 2;
    }
    const auto preset = synth::preset_by_name(positional[1]);
    if (!preset) {
      std::fprintf(stderr, "unknown preset %s\n", positional[1].c_str());
      return 2;
    }
    const auto t = Clock::now();
    synth::generate_scene(*preset, 1, {}, dir);
    std::printf("generated %s in %.1f s\n", positional[1].c_str(), since(t));
  }

  graph::Registry registry;
  nodes::register_depth_render(registry);
  nodes::register_scene_index(registry);
  nodes::register_coarse_visibility(registry);
  nodes::register_ray_refine(registry);

  auto scene = std::make_shared<const scene::Scene>(scene::load_scene(dir));
  const std::filesystem::path global = dir / "visibility_eval_global";
  std::filesystem::remove_all(global);
  const nodes::SceneContext ctx{scene, std::make_shared<scene::ImageStore>(), global};
  std::size_t total_faces = 0;

  auto t = Clock::now();
  graph::NodeHarness depth(registry, "DepthRender", depth_impl);
  depth.param("resolution", depth_resolution).input("scene", ctx).run();
  const double depth_s = since(t);
  const double depth_rss = peak_rss_mib();
  const nodes::DepthMaps& maps = depth.output<nodes::DepthMaps>("depth");

  t = Clock::now();
  graph::NodeHarness index_node(registry, "SceneIndex");
  index_node.input("scene", ctx).run();
  const double index_s = since(t);
  const nodes::SceneIndexPacket& index = index_node.output<nodes::SceneIndexPacket>("index");

  scene::RayCaster truth;
  truth.add_mesh(scene::load_mesh(dir / "truth" / "mesh.ply"));
  truth.commit();

  std::map<std::string, Tally> totals, vertex_totals;
  double refine_s = 0, undecided = 0, coarse_total_s = 0, geometric_pairs = 0;
  for (const scene::Tile& tile_desc : scene->tiles) {
    nodes::TileInput tile;
    tile.id = tile_desc.id;
    tile.tile = &tile_desc;
    tile.mesh = std::make_shared<const scene::TriangleMesh>(scene->load_tile_mesh(tile_desc));
    for (std::size_t v : scene->tile_views(tile_desc)) tile.views.push_back(static_cast<std::uint32_t>(v));
    const scene::TriangleMesh& mesh = *tile.mesh;
    total_faces += mesh.num_faces();

    // Truth for every face pair passing the geometric tests and every vertex pair inside the
    // photo: truly_visible[f] / vertex_truly_visible[v] = sorted views.
    const nodes::TileFaceFrames frames(mesh);
    auto unobstructed = [&](const Eigen::Vector3d& from, const scene::Camera& cam) {
      const Eigen::Vector3d to_cam = cam.center() - from;
      const float len = static_cast<float>(to_cam.norm());
      return !truth.occluded(from.cast<float>(), (to_cam / len).cast<float>(), kTruthSkip, len);
    };
    std::vector<std::vector<std::uint32_t>> per_view_visible(tile.views.size()), per_view_vertices(tile.views.size());
    tbb::parallel_for(std::size_t{0}, tile.views.size(), [&](std::size_t i) {
      const std::uint32_t view = tile.views[i];
      const scene::Camera& cam = scene->views[view].camera;
      const auto projected = nodes::project_vertices(mesh, cam, Eigen::Vector2d::Ones());
      for (std::size_t f = 0; f < mesh.num_faces(); ++f)
        if (nodes::test_face_geometry(f, mesh, frames, projected, cam, view, kCosLimit) &&
            unobstructed(frames.centroids[f], cam))
          per_view_visible[i].push_back(static_cast<std::uint32_t>(f));
      for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
        if (nodes::vertex_in_image(projected[v], cam) && unobstructed(mesh.vertices[v].cast<double>(), cam))
          per_view_vertices[i].push_back(static_cast<std::uint32_t>(v));
    });
    std::vector<std::vector<std::uint32_t>> truly_visible(mesh.num_faces()), vertex_truly_visible(mesh.num_vertices());
    for (std::size_t i = 0; i < tile.views.size(); ++i) {
      for (std::uint32_t f : per_view_visible[i]) truly_visible[f].push_back(tile.views[i]);
      for (std::uint32_t v : per_view_vertices[i]) vertex_truly_visible[v].push_back(tile.views[i]);
    }
    for (auto& v : truly_visible) std::sort(v.begin(), v.end());
    for (auto& v : vertex_truly_visible) std::sort(v.begin(), v.end());

    auto score = [&](const std::string& name, const nodes::Candidates& c, double seconds) {
      Tally tally;
      tally.seconds = seconds;
      for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
        const auto& truth_views = truly_visible[f];
        tally.visible_truth += truth_views.size();
        std::size_t found = 0;
        for (const nodes::Candidate& e : c.of_face(f)) {
          ++tally.pairs;
          if (std::binary_search(truth_views.begin(), truth_views.end(), e.view)) ++found;
          else ++tally.occluded_pairs;
        }
        tally.missed += truth_views.size() - found;
      }
      totals[name].add(tally);
      Tally vertex_tally;
      for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
        const auto& truth_views = vertex_truly_visible[v];
        vertex_tally.visible_truth += truth_views.size();
        std::size_t found = 0;
        for (const std::uint32_t view : c.of_vertex(v)) {
          ++vertex_tally.pairs;
          if (std::binary_search(truth_views.begin(), truth_views.end(), view)) ++found;
          else ++vertex_tally.occluded_pairs;
        }
        vertex_tally.missed += truth_views.size() - found;
      }
      vertex_totals[name].add(vertex_tally);
    };

    t = Clock::now();
    graph::NodeHarness coarse(registry, "CoarseVisibility", "depth_map");
    coarse.input("scene", ctx).input("tile", tile).input("depth", maps).tile(tile.id).run();
    const double coarse_s = since(t);
    coarse_total_s += coarse_s;
    geometric_pairs += coarse.stats().at("geometric_pairs");
    t = Clock::now();
    graph::NodeHarness refine(registry, "RayRefine");
    // Handed over as the executor does: nothing else reads the coarse table.
    refine.input("scene", ctx).input("tile", tile).hand_over("candidates", coarse.release_output("candidates"))
        .input("index", index).tile(tile.id).run();
    const double rs = since(t);
    refine_s += rs;
    undecided += refine.stats().at("undecided_pairs");
    score("default (depth_map + ray_refine)", refine.output<nodes::Candidates>("candidates"), coarse_s + rs);

    t = Clock::now();
    graph::NodeHarness local(registry, "CoarseVisibility", "tile_local");
    local.input("scene", ctx).input("tile", tile).tile(tile.id).run();
    score("tile_local", local.output<nodes::Candidates>("candidates"), since(t));

    t = Clock::now();
    graph::NodeHarness rays(registry, "CoarseVisibility", "rays_only");
    rays.input("scene", ctx).input("tile", tile).input("index", index).tile(tile.id).run();
    score("rays_only", rays.output<nodes::Candidates>("candidates"), since(t));
  }

  std::printf("scene %s: %zu views, %zu tiles, %zu tile faces\n", dir.c_str(), scene->views.size(),
              scene->tiles.size(), total_faces);
  std::printf("DepthRender %s: %.2f s at resolution %.2f, depth range %.2f..%.2f, peak RSS after it %.0f MiB\n", depth_impl.c_str(), depth_s,
              maps.resolution, maps.min_depth, maps.max_depth, depth_rss);
  std::printf("SceneIndex: %.2f s, voxel %.4f, %zu active voxels, %.1f MiB\n", index_s, index.index->voxel_size(),
              index.index->active_voxels(), index.index->memory_bytes() / 1048576.0);
  std::printf("RayRefine: %.0f undecided pairs in %.2f s\n", undecided, refine_s);
  const IndexAccuracy acc = measure_index_accuracy(*scene, *index.index);
  const std::size_t exact_free = acc.segments - acc.both - acc.missed;
  std::printf("SceneIndex vs exact rays on all tile meshes: %zu segments, %zu blocked by both, %zu missed by the "
              "index, %zu false alarms (%.2f %% of the %zu exactly free); index first hit earlier by %.2f / %.2f / "
              "%.2f voxels (median / 95th percentile / max)\n",
              acc.segments, acc.both, acc.missed, acc.false_alarms, 100.0 * acc.false_alarms / std::max<std::size_t>(1, exact_free),
              exact_free, quantile(acc.early_voxels, 0.5), quantile(acc.early_voxels, 0.95),
              quantile(acc.early_voxels, 1.0));
  // Face-view pairs each node handles per second (all threads together); the ray-cast DepthRender
  // counts no triangles.
  const double triangles_drawn = depth.stats().count("triangles_drawn") ? depth.stats().at("triangles_drawn") : 0;
  if (triangles_drawn > 0)
    std::printf("throughput: DepthRender %.0f triangle-view pairs/s, ", triangles_drawn / std::max(1e-9, depth_s));
  else
    std::printf("throughput: ");
  std::printf("SceneIndex %.0f faces/s, CoarseVisibility depth_map %.0f geometric pairs/s (%.2f s), RayRefine %.0f "
              "undecided pairs/s\n",
              total_faces / std::max(1e-9, index_s), geometric_pairs / std::max(1e-9, coarse_total_s), coarse_total_s,
              undecided / std::max(1e-9, refine_s));
  std::printf("%-34s %12s %10s %10s %9s %12s\n", "impl", "pairs", "error%", "missed%", "seconds", "pairs/s");
  for (const auto& [name, tl] : totals)
    std::printf("%-34s %12.0f %10.4f %10.4f %9.2f %12.0f\n", name.c_str(), tl.pairs,
                100.0 * tl.occluded_pairs / std::max(1.0, tl.pairs), 100.0 * tl.missed / std::max(1.0, tl.visible_truth),
                tl.seconds, tl.pairs / std::max(1e-9, tl.seconds));
  std::printf("vertex candidate sets (truth: inside the photo and unobstructed from the vertex)\n");
  std::printf("%-34s %12s %10s %10s\n", "impl", "pairs", "error%", "missed%");
  for (const auto& [name, tl] : vertex_totals)
    std::printf("%-34s %12.0f %10.4f %10.4f\n", name.c_str(), tl.pairs,
                100.0 * tl.occluded_pairs / std::max(1.0, tl.pairs), 100.0 * tl.missed / std::max(1.0, tl.visible_truth));
  std::printf("peak RSS %.0f MiB\n", peak_rss_mib());
  return 0;
}
