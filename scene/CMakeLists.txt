# The scene layer: cameras, views, photos (OIIO ImageCache), tile meshes, ray casting, importers.
# Heavy headers (OIIO, Embree) stay inside the .cpp files listed here.
add_library(utexgen_scene STATIC
  atomic_file.cpp
  camera.cpp
  colmap.cpp
  image_store.cpp
  strip_cache.cpp
  image_write.cpp
  mesh.cpp
  mesh_cleanup.cpp
  obj_reader.cpp
  ply_reader.cpp
  ply_writer.cpp
  raycaster.cpp
  georeference.cpp
  scene.cpp
  scene_json.cpp
  texrecon_cam.cpp
  tiles_json.cpp
  tiling.cpp
)
target_include_directories(utexgen_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(utexgen_scene
  PUBLIC Eigen3::Eigen
  PRIVATE OpenImageIO::OpenImageIO embree OpenMeshCore nlohmann_json::nlohmann_json TBB::tbb)
