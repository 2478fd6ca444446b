#pragma once
// Fingerprints of a scene's inputs for the caches of global products (depth maps, SceneIndex):
// a product is reused only when the fingerprint it was written with matches the current one.

#include <cstdint>
#include <string>
#include <string_view>

#include "core/hash.h"
#include "scene/scene.h"

namespace utx::scene {

// The fields of a fingerprint, hashed with core::Fnv1a64 from its manifest basis: bytes followed
// by a 0xff separator, so ("ab", "c") and ("a", "bc") differ; numbers as their 8 bytes. The values
// already written into manifests stay valid only while this encoding stays as it is.
class Fingerprint {
 public:
  Fingerprint& add(std::string_view bytes);
  Fingerprint& add(double value);
  Fingerprint& add(std::int64_t value);
  std::string hex() const { return core::to_hex(hash_.value()); }

 private:
  core::Fnv1a64 hash_{core::Fnv1a64::kManifestBasis};
};

// The number of views, then every view's camera fields (scene/camera_fields.h) in scene order.
void add_cameras(Fingerprint& fp, const Scene& scene);
// The local origin (when not 0), every tile's id, box and mesh file (path, size, modification time). Throws SceneError naming a
// mesh file that cannot be read.
void add_tile_meshes(Fingerprint& fp, const Scene& scene);

}  // namespace utx::scene
