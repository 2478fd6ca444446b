utexgen_node_library(utexgen_node_photo_consistency
  color_outliers.cpp
  face_view_sampling.cpp
  mean_shift_node.cpp
)
target_link_libraries(utexgen_node_photo_consistency PRIVATE TBB::tbb)
