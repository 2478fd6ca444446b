add_library(utexgen_report
  html_report.cpp
  palette.cpp
  run_folder_report.cpp
  top_down_raster.cpp
)
utexgen_include_view(utexgen_report PUBLIC core scene synth eval report)
target_link_libraries(utexgen_report PUBLIC utexgen_scene utexgen_eval nlohmann_json::nlohmann_json Eigen3::Eigen)
