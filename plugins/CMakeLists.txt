# Alternative node implementations built as shared libraries, loaded at run time. A plugin
# implements node types, so it may include what a node folder may: core/, graph/, scene/ and
# nodes/common (headers only: it links the framework, nothing of the texturing nodes).
function(utexgen_add_plugin name)
  cmake_parse_arguments(P "" "" "SOURCES;LIBS" ${ARGN})
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  add_library(${name} MODULE ${P_SOURCES})
  target_link_libraries(${name} PRIVATE utexgen_graph ${P_LIBS})
  utexgen_include_view(${name} PRIVATE scene nodes/common ${folder})
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${UTEXGEN_PLUGIN_OUTPUT_DIR})
endfunction()

# --- plugins (one line each) ---
add_subdirectory(nearest_view)
# --- end plugins ---
