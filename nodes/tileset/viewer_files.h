#pragma once
// The browser viewer of a run's tileset: OUT/viewer/index.html and tileset_viewer.js (from the
// project's viewer/ folder, built into the program) beside three.js's three.min.js,
// GLTFLoader.js and OrbitControls.js, copied from Debian's libjs-three. No network is needed;
// browsers refuse fetch() from file://, so `utexgen view OUT` serves the folder.

#include <filesystem>
#include <string>

namespace utx::nodes::tileset {

// Where libjs-three installs its files (a CMake cache variable, UTEXGEN_THREEJS_DIR).
std::filesystem::path threejs_dir();

// Writes the viewer into `dir` (atomically, file by file); `max_error` is the default screen-space
// error limit in pixels. Returns why the viewer was not written (three.js missing), else empty.
std::string write_viewer(const std::filesystem::path& dir, double max_error);

}  // namespace utx::nodes::tileset
