# The framework: ports, parameters, descriptors, registry, pipeline loading and validation, the TBB
# executor, plugins, progress, dot export, cache keys, NodeHarness. No photogrammetry, no heavy
# libraries; includes only core/ and itself. Shared, so that plugins and the executable use one registry implementation.
add_library(utexgen_graph SHARED
  cache_key.cpp
  diagnostics.cpp
  dot_export.cpp
  edit_distance.cpp
  executor.cpp
  interrupter.cpp
  harness.cpp
  json_limits.cpp
  json_location.cpp
  node.cpp
  node_checks.cpp
  node_docs.cpp
  param.cpp
  pipeline.cpp
  pipeline_extends.cpp
  pipeline_json.cpp
  pipeline_load.cpp
  pipeline_validate.cpp
  plugin_loader.cpp
  progress.cpp
  registry.cpp
  run_report.cpp
  tile_results.cpp
  work_share.cpp
)
utexgen_include_view(utexgen_graph PUBLIC core graph)
target_link_libraries(utexgen_graph PUBLIC utexgen_core TBB::tbb nlohmann_json::nlohmann_json PRIVATE ${CMAKE_DL_LIBS})
if(UTEXGEN_SANITIZE OR UTEXGEN_FUZZ)
  # oneTBB 2021.8's graph_task::destruct_and_deallocate downcasts `this` after running its
  # destructor; UBSan's vptr check flags that inside TBB's own header. Only this file
  # instantiates flow-graph tasks.
  set_source_files_properties(executor.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr SKIP_UNITY_BUILD_INCLUSION ON)
endif()

if(UTEXGEN_BUILD_TESTS OR UTEXGEN_BUILD_BENCH OR UTEXGEN_FUZZ)
  # The framework's own test node types, shared by its tests, a benchmark and a fuzz target.
  add_library(utexgen_graph_testing STATIC testing/test_nodes.cpp)
  target_link_libraries(utexgen_graph_testing PUBLIC utexgen_graph)
endif()
