# The scene-wide occupancy index (OpenVDB, confined to scene_index.cpp) and the exact/indexed
# segment occlusion test built on it.
add_library(utexgen_scene_index STATIC
  scene_index.cpp
  segment_occlusion.cpp
  scene_fingerprint.cpp)
target_link_libraries(utexgen_scene_index
  PUBLIC utexgen_scene Eigen3::Eigen
  PRIVATE OpenVDB::openvdb TBB::tbb)
