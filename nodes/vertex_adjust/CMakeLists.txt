utexgen_node_library(utexgen_node_vertex_adjust
  register.cpp
  patch_builder.cpp
  global_reference.cpp
  tile_leveling.cpp
  pinned_vertices.cpp
)
target_link_libraries(utexgen_node_vertex_adjust PRIVATE TBB::tbb)

# Hand-made scenes for the colour tests and benchmarks; built only when one of them needs it.
add_library(utexgen_colour_testing STATIC EXCLUDE_FROM_ALL testing/colour_test_scene.cpp)
utexgen_include_view(utexgen_colour_testing PRIVATE nodes/vertex_adjust)
target_link_libraries(utexgen_colour_testing PUBLIC utexgen_node_common)
