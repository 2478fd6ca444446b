# One test binary per node folder: utexgen_<folder>_tests.
# --- node tests (one block each) ---
utexgen_add_test(utexgen_vertex_adjust_tests SOURCES vertex_adjust_test.cpp
  LIBS utexgen_node_vertex_adjust utexgen_node_mvc_interpolate utexgen_colour_testing)
utexgen_add_test(utexgen_mvc_interpolate_tests SOURCES mvc_interpolate_test.cpp
  LIBS utexgen_node_vertex_adjust utexgen_node_mvc_interpolate utexgen_colour_testing)
utexgen_add_test(utexgen_photo_consistency_tests SOURCES photo_consistency_test.cpp
  LIBS utexgen_node_photo_consistency utexgen_scene TBB::tbb)
utexgen_add_test(utexgen_graph_cut_select_tests SOURCES graph_cut_select_test.cpp
  LIBS utexgen_node_graph_cut_select)
utexgen_add_test(utexgen_bake_tests
  SOURCES bake_test.cpp bake_glb_test.cpp bake_packer_test.cpp bake_test_scene.cpp
  LIBS utexgen_node_bake utexgen_scene TinyGLTF::TinyGLTF TBB::tbb nlohmann_json::nlohmann_json)
# --- end node tests ---
