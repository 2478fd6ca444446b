# One libFuzzer target per parser, each with a seed corpus in fuzz/corpus/<name>/ (docs/fuzzing.md;
# scripts/fuzz runs them). Only with UTEXGEN_FUZZ, so the libraries linked here are instrumented.
set(UTEXGEN_FUZZERS)
function(utexgen_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(UTEXGEN_FUZZERS ${UTEXGEN_FUZZERS} ${name} PARENT_SCOPE)
endfunction()

# The pipeline file against the framework's test node types (every parameter kind, both scopes).
utexgen_add_fuzzer(fuzz_pipeline
  SOURCES pipeline_fuzzer.cpp
  LIBS utexgen_graph_testing)
utexgen_add_fuzzer(fuzz_scene_json SOURCES scene_json_fuzzer.cpp LIBS utexgen_scene_formats)
utexgen_add_fuzzer(fuzz_tiles_json SOURCES tiles_json_fuzzer.cpp LIBS utexgen_scene_formats)
utexgen_add_fuzzer(fuzz_colmap_text SOURCES colmap_fuzzer.cpp LIBS utexgen_scene_formats)
target_compile_definitions(fuzz_colmap_text PRIVATE UTEXGEN_FUZZ_COLMAP_BINARY=0)
utexgen_add_fuzzer(fuzz_colmap_binary SOURCES colmap_fuzzer.cpp LIBS utexgen_scene_formats)
target_compile_definitions(fuzz_colmap_binary PRIVATE UTEXGEN_FUZZ_COLMAP_BINARY=1)
utexgen_add_fuzzer(fuzz_nvm SOURCES nvm_fuzzer.cpp LIBS utexgen_scene_formats)
utexgen_add_fuzzer(fuzz_bundler SOURCES bundler_fuzzer.cpp LIBS utexgen_scene_formats)
utexgen_add_fuzzer(fuzz_odm_coords SOURCES odm_coords_fuzzer.cpp LIBS utexgen_scene_formats)
utexgen_add_fuzzer(fuzz_ply SOURCES ply_fuzzer.cpp LIBS utexgen_scene_formats)
utexgen_add_fuzzer(fuzz_obj SOURCES obj_fuzzer.cpp LIBS utexgen_scene_formats)
utexgen_add_fuzzer(fuzz_png SOURCES png_fuzzer.cpp LIBS utexgen_scene_formats)

add_custom_target(utexgen_fuzzers DEPENDS ${UTEXGEN_FUZZERS})
