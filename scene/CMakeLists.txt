# The scene's file formats: meshes (PLY, OBJ), COLMAP models, NVM, Bundler, ODM's coords.txt,
# scene.json, tiles.json, cameras, and
# the PNG reader of DecodePhotos. No image or ray-tracing library (libdeflate only inflates), so
# the fuzz targets (fuzz/) build and link only this part.
add_library(utexgen_scene_formats STATIC
  bundler.cpp
  camera.cpp
  colmap.cpp
  mesh.cpp
  mesh_cleanup.cpp
  nvm.cpp
  obj_reader.cpp
  odm_coords.cpp
  ply_reader.cpp
  ply_writer.cpp
  png_reader.cpp
  png_writer.cpp
  scene_json.cpp
  srgb.cpp
  text_lines.cpp
  tile_box_reach.cpp
  tile_cells.cpp
  tile_id.cpp
  tiles_json.cpp
  utm.cpp
)
utexgen_include_view(utexgen_scene_formats PUBLIC core scene)
target_link_libraries(utexgen_scene_formats
  PUBLIC utexgen_core Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb PkgConfig::libdeflate)
if(UTEXGEN_FUZZ)
  return()  # the fuzz targets need the formats only
endif()

# The scene layer: views, photos (OIIO ImageCache), ray casting, scene loading, tiling.
# Heavy headers (OIIO, Embree) stay inside the .cpp files listed here.
add_library(utexgen_scene STATIC
  image_store.cpp
  strip_cache.cpp
  decoded_photo.cpp
  jpeg_rows.cpp
  image_write.cpp
  raycaster.cpp
  georeference.cpp
  local_origin.cpp
  camera_exports.cpp
  odm_project.cpp
  scene.cpp
  scene_cut.cpp
  scene_source.cpp
  texrecon_cam.cpp
  tiling.cpp
)
target_link_libraries(utexgen_scene
  PUBLIC utexgen_scene_formats Eigen3::Eigen
  PRIVATE OpenImageIO::OpenImageIO JPEG::JPEG PkgConfig::libdeflate embree nlohmann_json::nlohmann_json TBB::tbb)
