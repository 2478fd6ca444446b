# What more than one node folder uses: packet types and helpers (nodes/common).
add_subdirectory(common)

# One folder per node type; each adds a static library utexgen_node_<folder> exposing
# `void register_<folder>(utx::graph::Registry&)` in <folder>/register.h. A node folder includes
# only core/, graph/, scene/, nodes/common and itself, and links no other node folder's library.
function(utexgen_node_library target)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  add_library(${target} STATIC ${ARGN})
  utexgen_include_view(${target} PRIVATE ${folder})
  target_link_libraries(${target} PUBLIC utexgen_node_common)
endfunction()
# --- node folders (one line each) ---
add_subdirectory(depth_render)
add_subdirectory(decode_photos)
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
utexgen_include_view(utexgen_nodes PRIVATE nodes)
target_link_libraries(utexgen_nodes PUBLIC utexgen_graph
  # --- node libraries (one line each) ---
  utexgen_node_depth_render
  utexgen_node_decode_photos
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
