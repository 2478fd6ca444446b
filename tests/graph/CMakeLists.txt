# Framework tests, with their own test node types (graph/testing/test_nodes.cpp), plus plugin fixtures.
set(UTEXGEN_GRAPH_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)          # broken plugins
set(UTEXGEN_GRAPH_FIXTURE_NODES_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixture_nodes) # the test nodes
function(utexgen_graph_fixture name dir)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE utexgen_graph)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${dir})
endfunction()
utexgen_graph_fixture(wrong_abi_plugin ${UTEXGEN_GRAPH_FIXTURE_DIR} fixtures/wrong_abi_plugin.cpp)
utexgen_graph_fixture(no_entry_plugin ${UTEXGEN_GRAPH_FIXTURE_DIR} fixtures/no_entry_plugin.cpp)
utexgen_graph_fixture(test_nodes_plugin ${UTEXGEN_GRAPH_FIXTURE_NODES_DIR} fixtures/test_nodes_plugin.cpp)
target_link_libraries(test_nodes_plugin PRIVATE utexgen_graph_testing)

utexgen_add_test(utexgen_graph_tests
  SOURCES framework_test.cpp contract_test.cpp pipeline_validation_test.cpp pipeline_limits_test.cpp pipeline_extends_test.cpp executor_test.cpp plugin_test.cpp
  LIBS utexgen_graph_testing Eigen3::Eigen)
target_compile_definitions(utexgen_graph_tests PRIVATE
  UTEXGEN_GRAPH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  UTEXGEN_GRAPH_FIXTURE_DIR="${UTEXGEN_GRAPH_FIXTURE_DIR}"
  UTEXGEN_GRAPH_FIXTURE_NODES_DIR="${UTEXGEN_GRAPH_FIXTURE_NODES_DIR}"
  UTEXGEN_PLUGIN_DIR="${UTEXGEN_PLUGIN_OUTPUT_DIR}")
add_dependencies(utexgen_graph_tests wrong_abi_plugin no_entry_plugin test_nodes_plugin nearest_view)

# The CLI on a file with five mistakes: all five reported with locations, exit status 2.
add_test(NAME utexgen_cli_validate_five_mistakes
  COMMAND ${CMAKE_COMMAND} -DUTEXGEN=$<TARGET_FILE:utexgen> -DPLUGIN_DIR=${UTEXGEN_GRAPH_FIXTURE_NODES_DIR}
          -DPIPELINE=${CMAKE_CURRENT_SOURCE_DIR}/data/five_mistakes.json -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_validate_test.cmake)

# docs/nodes is generated from the node descriptors: it must match what the binary prints.
add_test(NAME utexgen_node_docs_current
  COMMAND ${CMAKE_COMMAND} -DUTEXGEN=$<TARGET_FILE:utexgen> -DDOCS=${PROJECT_SOURCE_DIR}/docs/nodes
          -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/node_docs_generated -P ${CMAKE_CURRENT_SOURCE_DIR}/node_docs_current_test.cmake)
