add_library(utexgen_node_vertex_adjust STATIC
  register.cpp
  patch_builder.cpp
  window_sampler.cpp
  global_reference.cpp
  tile_leveling.cpp
  seam_measure.cpp
)
target_link_libraries(utexgen_node_vertex_adjust PUBLIC utexgen_node_types PRIVATE TBB::tbb)

# Hand-made scenes for the colour tests and benchmarks; built only when one of them needs it.
add_library(utexgen_colour_testing STATIC EXCLUDE_FROM_ALL testing/colour_test_scene.cpp)
target_link_libraries(utexgen_colour_testing PUBLIC utexgen_node_types)
