#pragma once
// Fingerprints of a scene's inputs for the caches of global products (depth maps, SceneIndex):
// a product is reused only when the fingerprint it was written with matches the current one.

#include <cstdint>
#include <string>
#include <string_view>

#include "scene/scene.h"

namespace utx::scene {

// FNV-1a, 64 bit: stable across runs and machines (std::hash is not).
class Fingerprint {
 public:
  Fingerprint& add(std::string_view bytes);
  Fingerprint& add(double value);
  Fingerprint& add(std::int64_t value);
  std::string hex() const;

 private:
  std::uint64_t state_ = 1469598103934665603ull;
};

// Every camera (name, intrinsics, pose) in scene order.
void add_cameras(Fingerprint& fp, const Scene& scene);
// The local origin (when not 0), every tile's id, box and mesh file (path, size, modification time). Throws SceneError naming a
// mesh file that cannot be read.
void add_tile_meshes(Fingerprint& fp, const Scene& scene);

}  // namespace utx::scene
