#pragma once
// Rendering a textured result from a camera with Embree: UV interpolation across the hit
// triangle and a bilinear texel lookup in OBJ's convention.

#include <memory>
#include <vector>

#include "eval/textured_mesh.h"
#include "scene/camera.h"
#include "scene/raycaster.h"

namespace utx::eval {

struct ResultRender {
  int width = 0, height = 0;
  std::vector<float> rgb;       // linear, mean over the samples that hit a textured face
  std::vector<float> coverage;  // fraction of samples that hit a textured face
  std::vector<float> filled;      // ... a textured face that was filled without a photo (part of coverage)
  std::vector<float> untextured;  // ... a face without texture
};

class ResultScene {
 public:
  explicit ResultScene(std::vector<TexturedMesh> meshes);
  const std::vector<TexturedMesh>& meshes() const { return meshes_; }
  const scene::RayCaster& caster() const { return *caster_; }  // every mesh's faces
  ResultRender render(const scene::Camera& camera, int supersample) const;

 private:
  std::vector<TexturedMesh> meshes_;
  std::unique_ptr<scene::RayCaster> caster_;
};

}  // namespace utx::eval
