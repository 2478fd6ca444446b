#include "tests/nodes/visibility_registry.h"

#include "nodes/coarse_visibility/register.h"
#include "nodes/depth_render/register.h"
#include "nodes/ray_refine/register.h"
#include "nodes/scene_index/register.h"

namespace utx::nodes {

graph::Registry& visibility_registry() {
  static graph::Registry registry = [] {
    graph::Registry r;
    register_depth_render(r);
    register_scene_index(r);
    register_coarse_visibility(r);
    register_ray_refine(r);
    return r;
  }();
  return registry;
}

}  // namespace utx::nodes
