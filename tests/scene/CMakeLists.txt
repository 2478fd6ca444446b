# The scene layer's tests: one binary (a process linking OIIO costs ~0.4 s to start).
utexgen_add_test(utexgen_scene_tests
  SOURCES
    atomic_file_test.cpp
    camera_exports_test.cpp
    camera_test.cpp
    colmap_test.cpp
    decoded_photo_test.cpp
    fingerprint_test.cpp
    image_test.cpp
    jpeg_rows_test.cpp
    png_reader_test.cpp
    strip_cache_test.cpp
    tile_cells_test.cpp
    mesh_test.cpp
    mesh_input_test.cpp
    raycaster_test.cpp
    scene_test.cpp
    scene_input_test.cpp
    tiling_test.cpp
  LIBS utexgen_scene utexgen_scene_index PkgConfig::libdeflate OpenImageIO::OpenImageIO JPEG::JPEG)
target_compile_definitions(utexgen_scene_tests PRIVATE UTEXGEN_SCENE_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Runs the `utexgen` binary (tile, info) as a user would.
utexgen_add_test(utexgen_scene_cli_tests
  SOURCES cli_test.cpp
  LIBS utexgen_scene)
add_dependencies(utexgen_scene_cli_tests utexgen)
