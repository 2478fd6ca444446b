#include "nodes/tileset/viewer_files.h"

#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/atomic_file.h"
#include "nodes/tileset/viewer_assets.h"

namespace utx::nodes::tileset {
namespace {

// Relative to threejs_dir(), as libjs-three lays them out.
const char* const kThreeFiles[][2] = {{"three.min.js", "three.min.js"},
                                      {"examples/js/loaders/GLTFLoader.js", "GLTFLoader.js"},
                                      {"examples/js/controls/OrbitControls.js", "OrbitControls.js"}};

void write_text(const std::filesystem::path& path, const std::string& text) {
  core::write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace

std::filesystem::path threejs_dir() { return UTEXGEN_THREEJS_DIR; }

std::string write_viewer(const std::filesystem::path& dir, double max_error) {
  std::vector<std::string> three;
  for (const auto& file : kThreeFiles) {
    std::ifstream in(threejs_dir() / file[0], std::ios::binary);
    if (!in)
      return "viewer not written: " + (threejs_dir() / file[0]).string() +
             " is missing (install Debian's libjs-three)";
    three.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::filesystem::create_directories(dir);
  for (std::size_t i = 0; i < three.size(); ++i) write_text(dir / kThreeFiles[i][1], three[i]);
  std::string page = viewer_index_html();
  std::ostringstream error;
  error << max_error;
  const std::string marker = "@MAX_ERROR@";
  const auto at = page.find(marker);
  if (at == std::string::npos) throw std::logic_error("viewer page without its " + marker + " marker");
  page.replace(at, marker.size(), error.str());
  write_text(dir / "tileset_viewer.js", viewer_script());
  write_text(dir / "index.html", page);
  return {};
}

}  // namespace utx::nodes::tileset
