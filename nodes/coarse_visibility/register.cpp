#include "nodes/coarse_visibility/register.h"

#include "nodes/common/candidates.h"
#include "nodes/common/depth_maps.h"
#include "nodes/common/ports/coarse_visibility.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/scene_index_packet.h"

namespace utx::nodes {

const graph::ParamTable<VisibilitySharedOptions>& visibility_shared_params() {
  static const auto table = graph::ParamTable<VisibilitySharedOptions>().real(
      "angle_limit_deg", &VisibilitySharedOptions::angle_limit_deg, 0.0, 90.0,
      "largest angle between face normal and direction to the camera");
  return table;
}

void register_coarse_visibility(graph::Registry& registry) {
  graph::NodeType t;
  t.type = "CoarseVisibility";
  t.doc =
      "The candidate views of every face and vertex of the tile: in front of the camera, inside the photo, "
      "facing it within the angle limit, and not occluded. Pairs whose occlusion needs an exact test are left "
      "Undecided for RayRefine.";
  t.scope = graph::Scope::PerTile;
  t.inputs = {ports::coarse_visibility::kScene.spec(), ports::coarse_visibility::kTile.spec(), ports::coarse_visibility::kDepth.spec(), ports::coarse_visibility::kIndex.spec()};
  t.outputs = {ports::coarse_visibility::kCandidates.spec()};
  t.params = visibility_shared_params().specs();
  registry.add_type(std::move(t));
  register_depth_map_visibility(registry);
  register_ray_visibility(registry);
}

}  // namespace utx::nodes
