# Test binaries: one per folder or node (a process that links OIIO costs ~0.4 s to start, so test
# cases are grouped into binaries, each one ctest entry).
set(UTEXGEN_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/data)

function(utexgen_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    UTEXGEN_TEST_DATA_DIR="${UTEXGEN_TEST_DATA_DIR}"
    UTEXGEN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# --- test folders (one line each) ---
add_subdirectory(core)
add_subdirectory(distributed)
add_subdirectory(graph)
add_subdirectory(layers)
add_subdirectory(nodes)
add_subdirectory(scene)
add_subdirectory(synth)
add_subdirectory(eval)
add_subdirectory(pipelines)
# --- end test folders ---
