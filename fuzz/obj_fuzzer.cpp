// An OBJ file as load_mesh reads it: decode, then clean. Every input either yields a mesh or
// throws MeshError.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "scene/mesh_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in{std::string(reinterpret_cast<const char*>(data), size)};
  try {
    utx::scene::TriangleMesh mesh = utx::scene::parse_obj(in, "fuzz.obj");
    utx::scene::MeshReport report;
    utx::scene::clean_mesh(mesh, report);
  } catch (const utx::scene::MeshError&) {
  }
  return 0;
}
