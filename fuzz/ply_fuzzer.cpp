// A PLY file (ASCII, binary little- or big-endian: the header says which) as load_mesh reads it:
// decode, then clean. Every input either yields a mesh or throws MeshError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene/mesh_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    utx::scene::TriangleMesh mesh =
        utx::scene::parse_ply(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.ply");
    utx::scene::MeshReport report;
    utx::scene::clean_mesh(mesh, report);
  } catch (const utx::scene::MeshError&) {
  }
  return 0;
}
