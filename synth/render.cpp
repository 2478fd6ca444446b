#include "synth/render.h"

#include <algorithm>
#include <limits>
#include <memory>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace utx::synth {

ViewRender render_view(const World& world, const scene::RayCaster& truth, const scene::TriangleMesh& truth_mesh,
                       const scene::Camera& camera, int supersample, const std::vector<Car>& cars) {
  ViewRender out;
  out.width = camera.width();
  out.height = camera.height();
  out.rgb.assign(static_cast<std::size_t>(out.width) * out.height * 3, 0.0f);
  out.coverage.assign(static_cast<std::size_t>(out.width) * out.height, 0.0f);

  std::vector<scene::TriangleMesh> car_meshes;
  std::unique_ptr<scene::RayCaster> car_caster;
  if (!cars.empty()) {
    car_caster = std::make_unique<scene::RayCaster>();
    for (const Car& car : cars) car_meshes.push_back(car_mesh(car));
    for (const auto& m : car_meshes) car_caster->add_mesh(m);
    car_caster->commit();
  }

  const int ss = std::max(1, supersample);
  const float weight = 1.0f / static_cast<float>(ss * ss);
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> covered_rows(out.height);  // (car, face)
  const Eigen::Vector3f origin = camera.center().cast<float>();

  tbb::parallel_for(tbb::blocked_range<int>(0, out.height), [&](const tbb::blocked_range<int>& rows) {
    std::vector<Eigen::Vector3f> origins, directions;
    std::vector<scene::RayHit> hits, car_hits;
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const std::size_t n = static_cast<std::size_t>(out.width) * ss * ss;
      origins.assign(n, origin);
      directions.resize(n);
      for (int x = 0; x < out.width; ++x)
        for (int b = 0; b < ss; ++b)
          for (int a = 0; a < ss; ++a) {
            const Eigen::Vector2d pixel(x + (a + 0.5) / ss, y + (b + 0.5) / ss);
            directions[(static_cast<std::size_t>(x) * ss + b) * ss + a] = camera.unproject_direction(pixel).cast<float>();
          }
      truth.intersect_many(origins, directions, 0.0f, std::numeric_limits<float>::infinity(), hits);
      if (car_caster) car_caster->intersect_many(origins, directions, 0.0f, std::numeric_limits<float>::infinity(), car_hits);
      for (int x = 0; x < out.width; ++x) {
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        float covered = 0;
        for (int s = 0; s < ss * ss; ++s) {
          const std::size_t r = static_cast<std::size_t>(x) * ss * ss + s;
          const scene::RayHit& h = hits[r];
          if (car_caster && car_hits[r].hit() && (!h.hit() || car_hits[r].t < h.t)) {
            const scene::RayHit& c = car_hits[r];
            sum += cars[c.mesh].albedo.cwiseProduct(world.shading(car_meshes[c.mesh].face_normal(c.face)));
            if (h.hit()) covered_rows[y].emplace_back(c.mesh, h.face);
          } else if (h.hit()) {
            const Eigen::Vector3d point = (origin + directions[r] * h.t).cast<double>();
            sum += world.true_colour(point, truth_mesh.face_normal(h.face));
            covered += 1;
          } else {
            sum += kSkyColour;
          }
        }
        const std::size_t p = static_cast<std::size_t>(y) * out.width + x;
        for (int c = 0; c < 3; ++c) out.rgb[p * 3 + c] = sum[c] * weight;
        out.coverage[p] = covered * weight;
      }
    }
  });

  out.faces_covered_by_car.resize(cars.size());
  for (const auto& row : covered_rows)
    for (const auto& [car, face] : row) out.faces_covered_by_car[car].push_back(face);
  for (auto& faces : out.faces_covered_by_car) {
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  }
  return out;
}

}  // namespace utx::synth
