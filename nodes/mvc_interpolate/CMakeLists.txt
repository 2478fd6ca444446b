utexgen_node_library(utexgen_node_mvc_interpolate
  register.cpp
  mean_value_interpolation.cpp
)
target_link_libraries(utexgen_node_mvc_interpolate PRIVATE TBB::tbb)
