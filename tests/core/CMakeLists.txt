utexgen_add_test(utexgen_core_tests SOURCES hash_test.cpp LIBS utexgen_core)
