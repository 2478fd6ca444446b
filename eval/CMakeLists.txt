# Scoring textured results (`utexgen eval`) and the reference baker used by its tests.
add_library(utexgen_eval STATIC
  compare.cpp
  face_checks.cpp
  holdout_eval.cpp
  json_file.cpp
  reference_baker.cpp
  report_page.cpp
  result_render.cpp
  run_record.cpp
  textured_mesh.cpp
  tile_seams.cpp
  truth_eval.cpp
  unseen_faces.cpp
)
utexgen_include_view(utexgen_eval PUBLIC core scene synth eval)
target_link_libraries(utexgen_eval
  PUBLIC utexgen_scene utexgen_synth Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb)
