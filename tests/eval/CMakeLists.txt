utexgen_add_test(utexgen_eval_tests SOURCES eval_test.cpp holdout_test.cpp tile_cells_test.cpp LIBS utexgen_eval utexgen_synth TBB::tbb nlohmann_json::nlohmann_json)
