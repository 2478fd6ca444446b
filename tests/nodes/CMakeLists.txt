# One test binary per node folder: utexgen_<folder>_tests.
# --- node tests (one block each) ---
utexgen_add_test(utexgen_depth_render_tests SOURCES depth_render_test.cpp depth_codes_test.cpp visibility_registry.cpp
  LIBS utexgen_node_depth_render utexgen_node_scene_index utexgen_node_coarse_visibility utexgen_node_ray_refine utexgen_visibility_testing utexgen_scene_index utexgen_scene TBB::tbb)
utexgen_add_test(utexgen_scene_index_tests SOURCES scene_index_test.cpp visibility_registry.cpp
  LIBS utexgen_node_depth_render utexgen_node_scene_index utexgen_node_coarse_visibility utexgen_node_ray_refine utexgen_visibility_testing utexgen_scene_index utexgen_scene TBB::tbb)
utexgen_add_test(utexgen_coarse_visibility_tests SOURCES coarse_visibility_test.cpp depth_test_margins_test.cpp view_culling_test.cpp visibility_registry.cpp
  LIBS utexgen_node_depth_render utexgen_node_scene_index utexgen_node_coarse_visibility utexgen_node_ray_refine utexgen_visibility_testing utexgen_scene_index utexgen_scene TBB::tbb)
utexgen_add_test(utexgen_ray_refine_tests SOURCES ray_refine_test.cpp visibility_registry.cpp
  LIBS utexgen_node_depth_render utexgen_node_scene_index utexgen_node_coarse_visibility utexgen_node_ray_refine utexgen_visibility_testing utexgen_scene_index utexgen_scene TBB::tbb)
utexgen_add_test(utexgen_vertex_adjust_tests SOURCES vertex_adjust_test.cpp
  LIBS utexgen_node_vertex_adjust utexgen_node_mvc_interpolate utexgen_colour_testing)
utexgen_add_test(utexgen_mvc_interpolate_tests SOURCES mvc_interpolate_test.cpp
  LIBS utexgen_node_vertex_adjust utexgen_node_mvc_interpolate utexgen_colour_testing)
utexgen_add_test(utexgen_photo_consistency_tests SOURCES photo_consistency_test.cpp
  LIBS utexgen_node_photo_consistency utexgen_scene TBB::tbb)
utexgen_add_test(utexgen_graph_cut_select_tests SOURCES graph_cut_select_test.cpp
  LIBS utexgen_node_graph_cut_select)
utexgen_add_test(utexgen_bake_tests
  SOURCES bake_test.cpp bake_fill_test.cpp bake_footprint_test.cpp bake_glb_test.cpp bake_packer_test.cpp bake_padding_edges_test.cpp bake_test_scene.cpp
  LIBS utexgen_node_bake utexgen_scene TinyGLTF::TinyGLTF TBB::tbb nlohmann_json::nlohmann_json)
utexgen_add_test(utexgen_tileset_tests SOURCES tileset_test.cpp tileset_axis_charts_test.cpp
  LIBS utexgen_node_tileset utexgen_scene TinyGLTF::TinyGLTF TBB::tbb nlohmann_json::nlohmann_json)
utexgen_add_test(utexgen_decode_photos_tests SOURCES decode_photos_test.cpp
  LIBS utexgen_node_decode_photos utexgen_scene OpenImageIO::OpenImageIO)
# --- end node tests ---

# Across all built-in nodes: one contract per type, every declared parameter read.
utexgen_add_test(utexgen_builtin_nodes_tests SOURCES builtin_params_test.cpp shipped_pipelines_test.cpp LIBS utexgen_nodes)
target_compile_definitions(utexgen_builtin_nodes_tests PRIVATE UTEXGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
