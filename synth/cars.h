#pragma once
// Moving objects: cars that stand on the ground in one photo only and are absent from the mesh.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "scene/camera.h"
#include "scene/mesh.h"
#include "scene/raycaster.h"
#include "synth/world.h"

namespace utx::synth {

struct Car {
  Eigen::Vector3d centre;  // on the ground, at the middle of the footprint
  double heading = 0;      // radians from +x
  double length = 4.4, width = 1.8, height = 1.5;
  Eigen::Vector3f albedo;
};

// Up to `count` cars on open ground visible from `camera` (the ray through a random pixel of the
// central image area must hit flat terrain away from buildings). Seeded by the photo index.
std::vector<Car> place_cars(const World& world, const scene::RayCaster& truth, const scene::TriangleMesh& truth_mesh,
                            const scene::Camera& camera, int count, std::uint64_t photo_index);

scene::TriangleMesh car_mesh(const Car& car);

}  // namespace utx::synth
