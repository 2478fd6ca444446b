// CoarseVisibility/depth_map (default): geometric tests, then the global depth map decides
// Visible / Occluded, leaving the pairs inside the zone of uncertainty Undecided for RayRefine.

#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>

#include <tbb/parallel_for.h>

#include "graph/registry.h"
#include "nodes/coarse_visibility/candidate_table.h"
#include "nodes/coarse_visibility/depth_test.h"
#include "nodes/coarse_visibility/face_view_test.h"
#include "nodes/coarse_visibility/register.h"
#include "nodes/coarse_visibility/visibility_stats.h"
#include "nodes/common/depth_maps.h"
#include "nodes/common/ports/coarse_visibility.h"
#include "nodes/common/run_inputs.h"

namespace utx::nodes {
namespace {

struct DepthMapVisibilityOptions {
  double uncertainty = 0.001;
  double same_surface = 0.5;
};

const graph::ParamTable<DepthMapVisibilityOptions>& depth_map_visibility_params() {
  static const auto table =
      graph::ParamTable<DepthMapVisibilityOptions>()
          .real("uncertainty", &DepthMapVisibilityOptions::uncertainty, 0.0, 0.1,
                "zone of uncertainty as a fraction of the global depth range (paper: 0.1%)")
          .real("same_surface", &DepthMapVisibilityOptions::same_surface, 0.0, 1.0,
                "fraction of the zone within which a face behind the map at all samples is taken as the surface the "
                "map saw (visible) without a ray");
  return table;
}

class DepthMapVisibility : public graph::Node {
 public:
  DepthMapVisibility(const VisibilitySharedOptions& shared, const DepthMapVisibilityOptions& own)
      : cos_limit_(std::cos(shared.angle_limit_deg * std::numbers::pi / 180.0)),
        uncertainty_(own.uncertainty),
        same_surface_(own.same_surface) {}

  void process(graph::NodeContext& ctx) const override {
    const auto start = std::chrono::steady_clock::now();
    const scene::Scene& scene = *ctx.in(ports::coarse_visibility::kScene).scene;
    const TileInput& tile = ctx.in(ports::coarse_visibility::kTile);
    const DepthMaps& depth = ctx.in(ports::coarse_visibility::kDepth);
    if (depth.views.size() != scene.views.size())
      throw std::invalid_argument("CoarseVisibility: tile " + tile.id + ": " + std::to_string(depth.views.size()) +
                                  " depth maps for " + std::to_string(scene.views.size()) + " views");
    const scene::TriangleMesh& mesh = *tile.mesh;
    const TileFaceFrames frames(mesh);
    const std::vector<FaceBlock> blocks = make_face_blocks(mesh);
    const std::vector<std::uint32_t> views = sorted_views(tile.views);
    const float zone = static_cast<float>(uncertainty_ * depth.depth_range());
    std::vector<ViewResult> results(views.size());
    std::atomic<std::size_t> geometric{0};

    tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t i) {
      ctx.check_cancelled();
      ViewResult& out = results[i];
      out.view = views[i];
      const scene::Camera& camera = scene.views.at(out.view).camera;
      const DepthMapInfo& info = depth.views[out.view];
      std::vector<ProjectedVertex> projected;
      const std::vector<std::uint8_t> seen = project_seen_blocks(mesh, blocks, camera, info.scale, projected);
      const scene::PixelRect rect = depth_window(projected, info.width, info.height);
      if (rect.empty()) return;
      const scene::ImageRegion region = depth.read(out.view, rect);
      const DepthMapWindow map{&region, info.width, info.height, zone, static_cast<float>(same_surface_ * zone),
                               info.codes.max_error()};
      std::size_t passed = 0;
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        if (seen[b]) {
          for (const std::uint32_t f : blocks[b].faces) {
            std::optional<Candidate> cand =
                test_face_geometry(f, mesh, frames, projected, camera, out.view, cos_limit_);
            if (!cand) continue;
            ++passed;
            const scene::Face& face = mesh.faces[f];
            const DepthVerdict verdict =
                face_depth_verdict(projected[face[0]], projected[face[1]], projected[face[2]], cand->depth, map);
            if (verdict == DepthVerdict::Occluded) continue;
            if (verdict == DepthVerdict::Undecided) cand->status = PairStatus::Undecided;
            out.faces.push_back(f);
            out.entries.push_back(*cand);
          }
          for (const std::uint32_t v : blocks[b].own_vertices)
            if (vertex_in_image(projected[v], camera) && vertex_depth_visible(projected[v], map))
              out.vertices.push_back(v);
        }
        out.end_block();
      }
      geometric += passed;
    });

    Candidates cands = assemble_candidates(mesh, blocks, results);
    report_visibility_stats(ctx, geometric.load(), cands, start);
    ctx.stat("zone_of_uncertainty", zone);
    ctx.out(ports::coarse_visibility::kCandidates, std::move(cands));
  }

 private:
  double cos_limit_;
  double uncertainty_;
  double same_surface_;
};

}  // namespace

void register_depth_map_visibility(graph::Registry& registry) {
  graph::NodeImpl d;
  d.type = "CoarseVisibility";
  d.impl = "depth_map";
  d.default_impl = true;
  // 2: vertex sets against the interpolated map surface instead of the deepest sample; 3: margins
  // widened by the error of the stored depths.
  d.version = 3;
  d.doc =
      "Per face and view: in front, inside the photo, facing the camera within the angle limit, then "
      "the global depth map: clearly in front -> Visible, clearly behind -> rejected, inside the zone "
      "of uncertainty -> Undecided (for RayRefine). Vertex candidate sets use only the vertex position "
      "and the global depth map, so they are the same in every tile.";
  d.required_inputs = {"depth"};
  d.params = depth_map_visibility_params().specs();
  d.create = [](const graph::Params& p) {
    return std::make_unique<DepthMapVisibility>(visibility_shared_params().read(p), depth_map_visibility_params().read(p));
  };
  registry.add_impl(std::move(d));
}

}  // namespace utx::nodes
