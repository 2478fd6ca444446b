# Packet types shared between nodes (header-only).
add_library(utexgen_node_types INTERFACE)
target_include_directories(utexgen_node_types INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(utexgen_node_types INTERFACE utexgen_graph utexgen_scene Eigen3::Eigen)

# One folder per node type; each adds a static library utexgen_node_<folder> exposing
# `void register_<folder>(utx::graph::Registry&)` in <folder>/register.h.
# --- node folders (one line each) ---
add_subdirectory(depth_render)
add_subdirectory(scene_index)
add_subdirectory(coarse_visibility)
add_subdirectory(ray_refine)
add_subdirectory(vertex_adjust)
add_subdirectory(mvc_interpolate)
add_subdirectory(photo_consistency)
add_subdirectory(graph_cut_select)
add_subdirectory(bake)
add_subdirectory(tileset)
# --- end node folders ---

# All built-in implementations, registered by one explicit call (nodes/builtin.h).
add_library(utexgen_nodes builtin.cpp)
target_include_directories(utexgen_nodes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(utexgen_nodes PUBLIC utexgen_graph
  # --- node libraries (one line each) ---
  utexgen_node_depth_render
  utexgen_node_scene_index
  utexgen_node_coarse_visibility
  utexgen_node_ray_refine
  utexgen_node_vertex_adjust
  utexgen_node_mvc_interpolate
  utexgen_node_photo_consistency
  utexgen_node_graph_cut_select
  utexgen_node_bake
  utexgen_node_tileset
  # --- end node libraries ---
)
