add_library(utexgen_node_coarse_visibility STATIC
  candidate_table.cpp
  depth_map_visibility.cpp
  depth_test.cpp
  face_view_test.cpp
  ray_visibility.cpp
  register.cpp)
target_link_libraries(utexgen_node_coarse_visibility
  PUBLIC utexgen_node_types utexgen_graph utexgen_scene utexgen_node_depth_render utexgen_scene_index
  PRIVATE TBB::tbb)

if(UTEXGEN_BUILD_TESTS OR UTEXGEN_BUILD_BENCH)
  # Hand-made scenes shared by the visibility tests and benchmarks.
  add_library(utexgen_visibility_testing STATIC testing/visibility_test_scene.cpp)
  target_link_libraries(utexgen_visibility_testing PUBLIC utexgen_node_types utexgen_scene)
endif()
