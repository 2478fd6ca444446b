utexgen_node_library(utexgen_node_depth_render
  depth_manifest.cpp
  depth_rasteriser.cpp
  depth_raycast.cpp
  depth_render_node.cpp)
target_link_libraries(utexgen_node_depth_render PRIVATE utexgen_scene_index nlohmann_json::nlohmann_json TBB::tbb)
