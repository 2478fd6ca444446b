# Synthetic aerial scenes with ground truth (`utexgen synth`).
add_library(utexgen_synth STATIC
  camera_plan.cpp
  cars.cpp
  generate.cpp
  photo_effects.cpp
  preset.cpp
  render.cpp
  scene_files.cpp
  tiling.cpp
  truth_mesh.cpp
  world.cpp
)
utexgen_include_view(utexgen_synth PUBLIC core scene synth)
target_link_libraries(utexgen_synth
  PUBLIC utexgen_scene Eigen3::Eigen
  PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
