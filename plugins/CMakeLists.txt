# Alternative node implementations built as shared libraries, loaded at run time.
function(utexgen_add_plugin name)
  cmake_parse_arguments(P "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} MODULE ${P_SOURCES})
  target_link_libraries(${name} PRIVATE utexgen_graph ${P_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${UTEXGEN_PLUGIN_OUTPUT_DIR})
endfunction()

# --- plugins (one line each) ---
add_subdirectory(nearest_view)
# --- end plugins ---
