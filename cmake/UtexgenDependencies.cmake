# Every third-party package, found once. The comments say which packaging pitfall a workaround is for.
find_package(PkgConfig REQUIRED)
pkg_check_modules(libdeflate REQUIRED IMPORTED_TARGET libdeflate)  # the PNG reader; Debian ships no CMake config for it
if(UTEXGEN_FUZZ)
  # The fuzz build compiles only core/, graph/ and the scene's file formats: scripts/fuzz needs no more.
  find_package(TBB 2021 CONFIG REQUIRED)
  find_package(nlohmann_json 3.11 CONFIG REQUIRED)
  find_package(Eigen3 3.4 CONFIG REQUIRED)
  return()
endif()
find_package(TBB 2021 CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)          # Tileset reads the tiles' .glb back; tests read every .glb
find_package(meshoptimizer CONFIG REQUIRED)     # Tileset's levels of detail
find_package(Boost 1.74 CONFIG REQUIRED)        # Boost.Beast (header-only): the server of `utexgen view`
find_package(Threads REQUIRED)

find_package(OpenImageIO 2.4 CONFIG REQUIRED)
find_package(JPEG REQUIRED)  # libjpeg-turbo: the photo store decodes JPEG rows straight from the photo (scene/jpeg_rows.h)
# Debian's OIIO target names /usr/include/opencv4, absent without OpenCV's dev files; OIIO's
# headers never include OpenCV.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_includes)
  list(FILTER _oiio_includes EXCLUDE REGEX "opencv")
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_includes}")
endif()

# OpenVDB only ships a Find module whose folder also shadows FindTBB/FindOpenEXR, and it forces
# BUILD_SHARED_LIBS on in our scope: confine both effects.
set(_saved_module_path ${CMAKE_MODULE_PATH})
set(_openvdb_module_dirs /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)
list(APPEND CMAKE_MODULE_PATH ${_openvdb_module_dirs})
find_package(OpenVDB REQUIRED)
set(CMAKE_MODULE_PATH ${_saved_module_path})
unset(BUILD_SHARED_LIBS)
unset(BUILD_SHARED_LIBS CACHE)

if(UTEXGEN_MPI AND NOT UTEXGEN_FUZZ)
  # The C API, through the C++ compiler; the deprecated C++ bindings are not wanted.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "No MPI library found: utexgen is built for runs of one process (install libopenmpi-dev for more)")
    set(UTEXGEN_MPI OFF)
  endif()
endif()
if(UTEXGEN_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
endif()
if(UTEXGEN_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()
