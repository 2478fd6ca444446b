#pragma once
// Rendering the truth from a camera with Embree: supersampled albedo x shading of the truth mesh,
// with optional cars in front. Rows are rendered in parallel; each pixel depends on nothing but
// its own rays, so the image is the same for any number of threads.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "scene/camera.h"
#include "scene/mesh.h"
#include "scene/raycaster.h"
#include "synth/cars.h"
#include "synth/world.h"

namespace utx::synth {

struct ViewRender {
  int width = 0, height = 0;
  std::vector<float> rgb;       // linear, width*height*3, top row first
  std::vector<float> coverage;  // per pixel: fraction of samples that hit the truth mesh (not a car, not sky)
  // Per car: truth faces hit by a sample ray that the car blocks (sorted, unique).
  std::vector<std::vector<std::uint32_t>> faces_covered_by_car;
};

inline const Eigen::Vector3f kSkyColour(0.62f, 0.72f, 0.86f);

ViewRender render_view(const World& world, const scene::RayCaster& truth, const scene::TriangleMesh& truth_mesh,
                       const scene::Camera& camera, int supersample, const std::vector<Car>& cars = {});

}  // namespace utx::synth
