# scripts/check-layers passes on the tree and fails, naming file, line and rule, on planted
# violations in a copy of it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME utexgen_check_layers
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.py ${PROJECT_SOURCE_DIR})
