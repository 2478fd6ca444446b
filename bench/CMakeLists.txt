# Google Benchmark binaries (not run by the test suite; see scripts/bench).
function(utexgen_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()

# --- benchmarks (one block each) ---
utexgen_add_bench(visibility_eval SOURCES visibility_eval.cpp
  LIBS utexgen_core utexgen_node_depth_render utexgen_node_scene_index utexgen_node_coarse_visibility utexgen_node_ray_refine
       utexgen_scene_index utexgen_synth utexgen_scene TBB::tbb)
utexgen_add_bench(utexgen_colour_bench SOURCES colour_bench.cpp
  LIBS utexgen_node_vertex_adjust utexgen_node_mvc_interpolate utexgen_colour_testing)
utexgen_add_bench(utexgen_selection_bench SOURCES selection_bench.cpp selection_synthetic_scene.cpp
  LIBS utexgen_node_photo_consistency utexgen_node_graph_cut_select utexgen_scene)
utexgen_add_bench(utexgen_executor_bench SOURCES executor_bench.cpp LIBS utexgen_graph)
utexgen_add_bench(utexgen_pipeline_bench SOURCES pipeline_validation_bench.cpp LIBS utexgen_graph_testing)
utexgen_add_bench(utexgen_bake_bench SOURCES bake_bench.cpp LIBS utexgen_node_bake utexgen_scene)
utexgen_add_bench(utexgen_scene_bench SOURCES scene_bench.cpp LIBS utexgen_scene)
utexgen_add_bench(utexgen_png_bench SOURCES png_bench.cpp LIBS utexgen_scene OpenImageIO::OpenImageIO)
utexgen_add_bench(utexgen_photo_store_bench SOURCES photo_store_bench.cpp LIBS utexgen_scene)
utexgen_add_bench(utexgen_colour_seams SOURCES colour_seams.cpp
  LIBS utexgen_node_vertex_adjust utexgen_node_mvc_interpolate utexgen_colour_testing)
utexgen_add_bench(utexgen_synth_timing SOURCES synth_timing.cpp LIBS utexgen_eval utexgen_synth)
# OpenMesh only here: the project's topology is its own edge arrays (docs/results.md, "Mesh topology").
find_package(OpenMesh CONFIG REQUIRED)
utexgen_add_bench(utexgen_topology_bench SOURCES topology_bench.cpp
  LIBS utexgen_node_vertex_adjust utexgen_node_common utexgen_scene OpenMeshCore)
target_compile_definitions(utexgen_topology_bench PRIVATE UTEXGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# --- end benchmarks ---
