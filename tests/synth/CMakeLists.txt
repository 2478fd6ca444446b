utexgen_add_test(utexgen_synth_tests SOURCES synth_test.cpp LIBS utexgen_synth TBB::tbb nlohmann_json::nlohmann_json)
