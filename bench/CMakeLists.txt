# Google Benchmark binaries (not run by the test suite; see scripts/bench).
function(utexgen_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()

# --- benchmarks (one block each) ---
# --- end benchmarks ---
