// RayRefine/embree_vdb: exact tests for the Undecided pairs only — Embree against the tile's own
// mesh, the SceneIndex for the part of the ray outside the tile's box. Visible entries (and the
// per-vertex sets, decided from global data only) pass through unchanged.

#include <chrono>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "graph/registry.h"
#include "nodes/common/candidates.h"
#include "nodes/common/ports/ray_refine.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/scene_index_packet.h"
#include "nodes/common/segment_occlusion_params.h"
#include "nodes/ray_refine/register.h"
#include "scene/index/segment_occlusion.h"
#include "scene/raycaster.h"

namespace utx::nodes {
namespace {

class RayRefineNode : public graph::Node {
 public:
  explicit RayRefineNode(const scene::SegmentOcclusionOptions& options) : options_(options) {}

  void process(graph::NodeContext& ctx) const override {
    const auto start = std::chrono::steady_clock::now();
    const scene::Scene& scene = *ctx.in(ports::ray_refine::kScene).scene;
    const TileInput& tile = ctx.in(ports::ray_refine::kTile);
    // Taken: where no other node reads CoarseVisibility's table (the shipped pipelines), it is moved
    // here instead of copied: a medium tile's table has millions of entries, tens of MB written
    // into fresh pages (docs/changelog.md).
    Candidates cands = ctx.take(ports::ray_refine::kCandidatesIn);
    const scene::TriangleMesh& mesh = *tile.mesh;
    if (cands.num_faces() != mesh.num_faces())
      throw std::invalid_argument("RayRefine: tile " + tile.id + ": candidates for " + std::to_string(cands.num_faces()) +
                                  " faces, mesh has " + std::to_string(mesh.num_faces()));

    const std::size_t pairs_in = cands.entries.size();
    std::vector<std::uint8_t> keep(pairs_in, 1);
    std::size_t undecided = 0;
    for (const Candidate& c : cands.entries) undecided += c.status == PairStatus::Undecided;
    if (undecided > 0) {
      scene::RayCaster tile_rays;  // built only when some pair needs it
      tile_rays.add_mesh(mesh);
      tile_rays.commit();
      const scene::SceneIndex* index = ctx.in(ports::ray_refine::kIndex).index.get();
      const scene::Box3 box = tile.tile != nullptr ? tile.tile->box : mesh.bounds();
      const scene::SegmentOcclusion occlusion(&tile_rays, box, index, options_);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.num_faces(), 256),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          ctx.check_cancelled();
                          for (std::size_t f = range.begin(); f != range.end(); ++f) {
                            const Eigen::Vector3d centroid = mesh.face_centroid(f);
                            for (std::uint32_t e = cands.face_offsets[f]; e < cands.face_offsets[f + 1]; ++e) {
                              const Candidate& c = cands.entries[e];
                              if (c.status != PairStatus::Undecided) continue;
                              const Eigen::Vector3d& eye = scene.views.at(c.view).camera.center();
                              keep[e] = occlusion.occluded(centroid, eye, c.cos_angle) ? 0 : 1;
                            }
                          }
                        });
    }

    // Occluded entries dropped and every status Visible, in place: entries only move down.
    std::size_t kept = 0;
    std::uint32_t begin = 0;
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      const std::uint32_t end = cands.face_offsets[f + 1];
      for (std::uint32_t e = begin; e < end; ++e) {
        if (!keep[e]) continue;
        Candidate& c = cands.entries[kept++];
        c = cands.entries[e];
        c.status = PairStatus::Visible;
      }
      begin = end;
      cands.face_offsets[f + 1] = static_cast<std::uint32_t>(kept);
    }
    cands.entries.resize(kept);
    const std::size_t refined_visible = kept - (pairs_in - undecided);

    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ctx.stat("pairs_in", static_cast<double>(pairs_in));
    ctx.stat("undecided_pairs", static_cast<double>(undecided));
    ctx.stat("refined_visible", static_cast<double>(refined_visible));
    ctx.stat("refined_occluded", static_cast<double>(undecided - refined_visible));
    ctx.stat("pairs_out", static_cast<double>(cands.entries.size()));
    ctx.stat("seconds", seconds);
    ctx.stat("rays_per_second", seconds > 0 ? undecided / seconds : 0.0);
    ctx.out(ports::ray_refine::kCandidates, std::move(cands));
  }

 private:
  scene::SegmentOcclusionOptions options_;
};

}  // namespace

void register_ray_refine(graph::Registry& registry) {
  graph::NodeType t;
  t.type = "RayRefine";
  t.doc = "Decides the Undecided face-view pairs CoarseVisibility left; outputs only Visible entries.";
  t.scope = graph::Scope::PerTile;
  t.inputs = {ports::ray_refine::kScene.spec(), ports::ray_refine::kTile.spec(), ports::ray_refine::kCandidatesIn.spec(),
              ports::ray_refine::kIndex.spec()};
  t.outputs = {ports::ray_refine::kCandidates.spec()};
  registry.add_type(std::move(t));

  graph::NodeImpl d;
  d.type = "RayRefine";
  d.impl = "embree_vdb";
  d.default_impl = true;
  d.doc =
      "Decides the Undecided face-view pairs with exact rays: Embree against the tile's own mesh, "
      "the SceneIndex for the rest of the scene outside the tile's box. Outputs only Visible entries; "
      "already decided entries pass through unchanged.";
  d.params = segment_occlusion_params().specs();
  d.create = [](const graph::Params& p) { return std::make_unique<RayRefineNode>(segment_occlusion_params().read(p)); };
  registry.add_impl(std::move(d));
}

}  // namespace utx::nodes
