# Tileset: the run's 3D Tiles 1.1 tileset with levels of detail, and its browser viewer.
set(UTEXGEN_THREEJS_DIR "/usr/share/javascript/three" CACHE PATH "three.js as Debian's libjs-three installs it")

# The viewer's page and script are built in (raw string literals), so the program needs no data folder.
set(_viewer_dir ${PROJECT_SOURCE_DIR}/viewer)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_viewer_dir}/index.html ${_viewer_dir}/tileset_viewer.js)
file(READ ${_viewer_dir}/index.html VIEWER_INDEX_HTML)
file(READ ${_viewer_dir}/tileset_viewer.js VIEWER_SCRIPT)
configure_file(viewer_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp @ONLY)

utexgen_node_library(utexgen_node_tileset
  axis_charts.cpp
  build_tileset.cpp
  finer_surface.cpp
  lod_mesh.cpp
  level0_pages.cpp
  page_resample.cpp
  rebake_level.cpp
  register.cpp
  simplify.cpp
  stale_contents.cpp
  tile_surface.cpp
  viewer_files.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp
)
target_compile_definitions(utexgen_node_tileset PRIVATE UTEXGEN_THREEJS_DIR="${UTEXGEN_THREEJS_DIR}")
target_link_libraries(utexgen_node_tileset
  PRIVATE meshoptimizer::meshoptimizer TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO TBB::tbb
          nlohmann_json::nlohmann_json)
