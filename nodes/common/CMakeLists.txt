# Packet types and helpers shared by node folders (and by plugins, which implement node types).
# Includes only core/, graph/, scene/ and itself.
add_library(utexgen_node_common STATIC
  atlas_packer.cpp
  depth_codes.cpp
  depth_maps.cpp
  edge_uses.cpp
  page_background.cpp
  seam_measure.cpp
  view_culling.cpp
  window_sampler.cpp
)
utexgen_include_view(utexgen_node_common PUBLIC core graph scene nodes/common)
target_link_libraries(utexgen_node_common
  PUBLIC utexgen_graph utexgen_scene Eigen3::Eigen
  PRIVATE TBB::tbb)
