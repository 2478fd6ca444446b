utexgen_node_library(utexgen_node_coarse_visibility
  candidate_table.cpp
  depth_map_visibility.cpp
  depth_test.cpp
  face_view_test.cpp
  ray_visibility.cpp
  register.cpp)
target_link_libraries(utexgen_node_coarse_visibility PUBLIC utexgen_scene_index PRIVATE TBB::tbb)

if(UTEXGEN_BUILD_TESTS OR UTEXGEN_BUILD_BENCH)
  # Hand-made scenes shared by the visibility tests and benchmarks.
  add_library(utexgen_visibility_testing STATIC testing/visibility_test_scene.cpp)
  utexgen_include_view(utexgen_visibility_testing PRIVATE nodes/coarse_visibility)
  target_link_libraries(utexgen_visibility_testing PUBLIC utexgen_node_common)
endif()
