add_library(utexgen_node_photo_consistency STATIC
  color_outliers.cpp
  face_view_sampling.cpp
  mean_shift_node.cpp
)
target_link_libraries(utexgen_node_photo_consistency PUBLIC utexgen_node_types PRIVATE TBB::tbb)
