add_library(utexgen_node_depth_render STATIC
  depth_maps.cpp
  depth_manifest.cpp
  depth_rasteriser.cpp
  depth_raycast.cpp
  depth_render_node.cpp
  view_culling.cpp)
target_link_libraries(utexgen_node_depth_render
  PUBLIC utexgen_node_types utexgen_graph utexgen_scene
  PRIVATE utexgen_scene_index nlohmann_json::nlohmann_json TBB::tbb)
