#include "nodes/builtin.h"

// --- node registration headers (one line each) ---
#include "nodes/depth_render/register.h"
#include "nodes/decode_photos/register.h"
#include "nodes/scene_index/register.h"
#include "nodes/coarse_visibility/register.h"
#include "nodes/ray_refine/register.h"
#include "nodes/mvc_interpolate/register.h"
#include "nodes/vertex_adjust/register.h"
#include "nodes/graph_cut_select/register.h"
#include "nodes/photo_consistency/register.h"
#include "nodes/bake/register.h"
#include "nodes/tileset/register.h"
// --- end node registration headers ---

namespace utx::nodes {

void register_builtin_nodes(graph::Registry& registry) {
  // --- node registration calls (one line each) ---
  register_depth_render(registry);
  register_decode_photos(registry);
  register_scene_index(registry);
  register_coarse_visibility(registry);
  register_ray_refine(registry);
  register_vertex_adjust(registry);
  register_mvc_interpolate(registry);
  register_photo_consistency(registry);
  register_graph_cut_select(registry);
  register_bake(registry);
  register_tileset(registry);
  // --- end node registration calls ---
  (void)registry;
}

}  // namespace utx::nodes
