# End-to-end tests drive the utexgen binary as a user does.
utexgen_add_test(utexgen_end_to_end_tests SOURCES end_to_end_test.cpp LIBS nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
target_compile_definitions(utexgen_end_to_end_tests PRIVATE UTEXGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(utexgen_end_to_end_tests utexgen)
set_tests_properties(utexgen_end_to_end_tests PROPERTIES TIMEOUT 900)
