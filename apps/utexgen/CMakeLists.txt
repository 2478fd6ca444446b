# The default pipeline is compiled in, so `utexgen run` works without a pipeline file.
file(READ ${PROJECT_SOURCE_DIR}/pipelines/utexgen.json UTEXGEN_DEFAULT_PIPELINE_JSON)
configure_file(default_pipeline.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_pipeline.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/pipelines/utexgen.json)

add_executable(utexgen
  main.cpp option_checks.cpp
  # --- command sources (one line each) ---
  cmd_run.cpp node_registry.cpp output_folder.cpp pipeline_file.cpp run_report_writer.cpp tile_inputs_key.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_pipeline.cpp
  cmd_report.cpp
  cmd_synth.cpp
  cmd_scene.cpp grid_arg.cpp
  cmd_graph.cpp
  cmd_eval.cpp
  cmd_view.cpp static_server.cpp served_file.cpp
  # --- end command sources ---
)
target_include_directories(utexgen PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(utexgen PRIVATE UTEXGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(utexgen PRIVATE CLI11::CLI11 utexgen_nodes
  # --- command libraries (one line each) ---
  utexgen_report TBB::tbb
  utexgen_synth
  utexgen_scene
  utexgen_eval
  utexgen_distributed
  Boost::headers Threads::Threads
  # --- end command libraries ---
)
# Boost.Beast and Asio are heavy headers: the server's source compiles alone, not in a unity batch.
set_source_files_properties(static_server.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
