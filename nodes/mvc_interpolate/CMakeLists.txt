add_library(utexgen_node_mvc_interpolate STATIC
  register.cpp
  mean_value_interpolation.cpp
)
target_link_libraries(utexgen_node_mvc_interpolate PUBLIC utexgen_node_types PRIVATE utexgen_node_vertex_adjust TBB::tbb)
