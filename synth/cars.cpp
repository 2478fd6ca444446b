#include "synth/cars.h"

#include <cmath>

#include "synth/rng.h"

namespace utx::synth {

std::vector<Car> place_cars(const World& world, const scene::RayCaster& truth, const scene::TriangleMesh& truth_mesh,
                            const scene::Camera& camera, int count, std::uint64_t photo_index) {
  Rng rng(world.seed(), Stream::Cars, photo_index);
  std::vector<Car> cars;
  for (int attempt = 0; attempt < 20 * count && static_cast<int>(cars.size()) < count; ++attempt) {
    const Eigen::Vector2d pixel(rng.uniform(0.2, 0.8) * camera.width(), rng.uniform(0.2, 0.8) * camera.height());
    const double heading = rng.uniform(0, 6.283185307179586);
    const Eigen::Vector3f colour(static_cast<float>(rng.uniform(0.05, 0.95)), static_cast<float>(rng.uniform(0.05, 0.95)),
                                 static_cast<float>(rng.uniform(0.05, 0.95)));
    const Eigen::Vector3d direction = camera.unproject_direction(pixel);
    const scene::RayHit hit = truth.intersect(camera.center().cast<float>(), direction.cast<float>());
    if (!hit.hit()) continue;
    const Eigen::Vector3d point = camera.center() + direction * hit.t;
    if (truth_mesh.face_normal(hit.face).z() < 0.9 || world.building_at(point.x(), point.y(), 4.0) >= 0) continue;
    bool clear = true;
    for (const Car& other : cars) clear = clear && (other.centre - point).head<2>().norm() > 6.0;
    if (!clear) continue;
    Car car;
    car.centre = Eigen::Vector3d(point.x(), point.y(), world.terrain_height(point.x(), point.y()));
    car.heading = heading;
    car.albedo = colour;
    cars.push_back(car);
  }
  return cars;
}

scene::TriangleMesh car_mesh(const Car& car) {
  const Eigen::Vector3d along(std::cos(car.heading), std::sin(car.heading), 0), across(-along.y(), along.x(), 0);
  scene::TriangleMesh mesh;
  // Bottom slightly below the ground so hills do not show a gap under the car.
  for (int k = 0; k < 8; ++k) {
    const double a = (k & 1) ? 0.5 : -0.5, b = (k & 2) ? 0.5 : -0.5, z = (k & 4) ? car.height : -0.3;
    mesh.vertices.push_back((car.centre + along * (a * car.length) + across * (b * car.width) + Eigen::Vector3d(0, 0, z)).cast<float>());
  }
  // Outward-facing quads of the box (vertex bit 0: along, bit 1: across, bit 2: up).
  const std::uint32_t quads[6][4] = {{4, 5, 7, 6}, {0, 2, 3, 1}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.faces.push_back({q[0], q[1], q[2]});
    mesh.faces.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

}  // namespace utx::synth
