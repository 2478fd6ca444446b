#include "nodes/coarse_visibility/register.h"

namespace utx::nodes {

graph::ParamSpec visibility_angle_param() {
  return graph::ParamSpec::real("angle_limit_deg", 75.0, 0.0, 90.0,
                                "largest angle between face normal and direction to the camera");
}

void register_coarse_visibility(graph::Registry& registry) {
  register_depth_map_visibility(registry);
  register_ray_visibility(registry);
}

}  // namespace utx::nodes
