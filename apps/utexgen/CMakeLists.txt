add_executable(utexgen
  main.cpp
  # --- command sources (one line each) ---
  # --- end command sources ---
)
target_include_directories(utexgen PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(utexgen PRIVATE UTEXGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(utexgen PRIVATE CLI11::CLI11 utexgen_nodes
  # --- command libraries (one line each) ---
  # --- end command libraries ---
)
