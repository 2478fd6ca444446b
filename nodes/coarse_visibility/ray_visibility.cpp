// CoarseVisibility/tile_local and /rays_only: the same geometric tests, then one exact ray per
// face–view pair (from the face centroid to the camera centre) instead of a depth map.
//   tile_local: rays against the tile's own mesh only — what a per-tile MVS-Texturing run sees;
//               blind to occluders in neighbour tiles (the baseline the paper improves on).
//   rays_only:  rays against the tile's mesh plus the SceneIndex outside the tile's box; as
//               accurate as the two-pass default, and the cost the two-pass scheme avoids.
// Every output entry is Visible, so RayRefine passes these through unchanged.

#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

#include <tbb/parallel_for.h>

#include "graph/registry.h"
#include "nodes/coarse_visibility/candidate_table.h"
#include "nodes/coarse_visibility/face_view_test.h"
#include "nodes/coarse_visibility/register.h"
#include "nodes/coarse_visibility/visibility_stats.h"
#include "nodes/common/ports/coarse_visibility.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/scene_index_packet.h"
#include "nodes/common/segment_occlusion_params.h"
#include "scene/index/segment_occlusion.h"
#include "scene/raycaster.h"

namespace utx::nodes {
namespace {

// A vertex has no normal of its own; its index skip is widened as for a face seen at 60 degrees.
constexpr double kVertexCosAngle = 0.5;

class RayVisibility : public graph::Node {
 public:
  // Without options the tile's own mesh is the only occluder (tile_local).
  RayVisibility(const VisibilitySharedOptions& shared, std::optional<scene::SegmentOcclusionOptions> index_options)
      : cos_limit_(std::cos(shared.angle_limit_deg * std::numbers::pi / 180.0)),
        use_index_(index_options.has_value()),
        options_(index_options.value_or(scene::SegmentOcclusionOptions{})) {}

  void process(graph::NodeContext& ctx) const override {
    const auto start = std::chrono::steady_clock::now();
    const scene::Scene& scene = *ctx.in(ports::coarse_visibility::kScene).scene;
    const TileInput& tile = ctx.in(ports::coarse_visibility::kTile);
    const scene::TriangleMesh& mesh = *tile.mesh;
    scene::RayCaster tile_rays;
    tile_rays.add_mesh(mesh);
    tile_rays.commit();
    const scene::SceneIndex* index = use_index_ ? ctx.in(ports::coarse_visibility::kIndex).index.get() : nullptr;
    const scene::Box3 box = tile.tile != nullptr ? tile.tile->box : mesh.bounds();
    const scene::SegmentOcclusion occlusion(&tile_rays, box, index, options_);

    const TileFaceFrames frames(mesh);
    const std::vector<FaceBlock> blocks = make_face_blocks(mesh);
    const std::vector<std::uint32_t> views = sorted_views(tile.views);
    std::vector<ViewResult> results(views.size());
    std::atomic<std::size_t> geometric{0};
    tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t i) {
      ctx.check_cancelled();
      ViewResult& out = results[i];
      out.view = views[i];
      const scene::Camera& camera = scene.views.at(out.view).camera;
      std::vector<ProjectedVertex> projected;
      const std::vector<std::uint8_t> seen =
          project_seen_blocks(mesh, blocks, camera, Eigen::Vector2d::Ones(), projected);
      std::size_t passed = 0;
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        if (seen[b]) {
          for (const std::uint32_t f : blocks[b].faces) {
            const std::optional<Candidate> cand =
                test_face_geometry(f, mesh, frames, projected, camera, out.view, cos_limit_);
            if (!cand) continue;
            ++passed;
            if (occlusion.occluded(frames.centroids[f], camera.center(), cand->cos_angle)) continue;
            out.faces.push_back(f);
            out.entries.push_back(*cand);
          }
          for (const std::uint32_t v : blocks[b].own_vertices)
            if (vertex_in_image(projected[v], camera) &&
                !occlusion.occluded(mesh.vertices[v].cast<double>(), camera.center(), kVertexCosAngle))
              out.vertices.push_back(v);
        }
        out.end_block();
      }
      geometric += passed;
    });

    Candidates cands = assemble_candidates(mesh, blocks, results);
    report_visibility_stats(ctx, geometric.load(), cands, start);
    ctx.out(ports::coarse_visibility::kCandidates, std::move(cands));
  }

 private:
  double cos_limit_;
  bool use_index_;
  scene::SegmentOcclusionOptions options_;
};

graph::NodeImpl ray_impl(std::string impl, std::string doc, bool use_index) {
  graph::NodeImpl d;
  d.type = "CoarseVisibility";
  d.impl = std::move(impl);
  d.doc = std::move(doc) + " Every candidate is Visible.";
  if (use_index) {
    d.required_inputs = {"index"};
    d.params = segment_occlusion_params().specs();
    d.create = [](const graph::Params& p) {
      return std::make_unique<RayVisibility>(visibility_shared_params().read(p), segment_occlusion_params().read(p));
    };
  } else {
    d.create = [](const graph::Params& p) {
      return std::make_unique<RayVisibility>(visibility_shared_params().read(p), std::nullopt);
    };
  }
  return d;
}

}  // namespace

void register_ray_visibility(graph::Registry& registry) {
  registry.add_impl(ray_impl("tile_local",
                             "Exact rays against the tile's own mesh only, for every face-view pair (the per-tile "
                             "MVS-Texturing baseline: blind to occluders in other tiles).",
                             false));
  registry.add_impl(ray_impl("rays_only",
                             "Exact rays for every face-view pair: the tile's mesh with Embree, the rest of the "
                             "scene through the SceneIndex; no depth-map pass.",
                             true));
}

}  // namespace utx::nodes
