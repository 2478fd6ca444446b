#include "eval/result_render.h"

#include <algorithm>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace utx::eval {

ResultScene::ResultScene(std::vector<TexturedMesh> meshes) : meshes_(std::move(meshes)), caster_(std::make_unique<scene::RayCaster>()) {
  for (const TexturedMesh& m : meshes_) caster_->add_mesh(m.mesh);
  caster_->commit();
}

ResultRender ResultScene::render(const scene::Camera& camera, int supersample) const {
  ResultRender out;
  out.width = camera.width();
  out.height = camera.height();
  out.rgb.assign(static_cast<std::size_t>(out.width) * out.height * 3, 0.0f);
  out.coverage.assign(static_cast<std::size_t>(out.width) * out.height, 0.0f);
  out.filled.assign(out.coverage.size(), 0.0f);
  out.untextured.assign(out.coverage.size(), 0.0f);
  const int ss = std::max(1, supersample);
  const Eigen::Vector3f origin = camera.center().cast<float>();

  tbb::parallel_for(tbb::blocked_range<int>(0, out.height), [&](const tbb::blocked_range<int>& rows) {
    std::vector<Eigen::Vector3f> origins, directions;
    std::vector<scene::RayHit> hits;
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const std::size_t n = static_cast<std::size_t>(out.width) * ss * ss;
      origins.assign(n, origin);
      directions.resize(n);
      for (int x = 0; x < out.width; ++x)
        for (int b = 0; b < ss; ++b)
          for (int a = 0; a < ss; ++a)
            directions[(static_cast<std::size_t>(x) * ss + b) * ss + a] =
                camera.unproject_direction({x + (a + 0.5) / ss, y + (b + 0.5) / ss}).cast<float>();
      caster_->intersect_many(origins, directions, 0.0f, std::numeric_limits<float>::infinity(), hits);
      for (int x = 0; x < out.width; ++x) {
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        int textured = 0, filled = 0, untextured = 0;
        for (int s = 0; s < ss * ss; ++s) {
          const scene::RayHit& h = hits[static_cast<std::size_t>(x) * ss * ss + s];
          if (!h.hit()) continue;
          const TexturedMesh& mesh = meshes_[h.mesh];
          const int texture = mesh.face_texture[h.face];
          if (texture < 0) {
            ++untextured;
            continue;
          }
          if (!mesh.face_filled.empty() && mesh.face_filled[h.face]) ++filled;
          const auto& uv = mesh.face_uv[h.face];
          const Eigen::Vector2f at = (1.0f - h.u - h.v) * uv[0] + h.u * uv[1] + h.v * uv[2];
          sum += mesh.textures[static_cast<std::size_t>(texture)].sample(at);
          ++textured;
        }
        const std::size_t p = static_cast<std::size_t>(y) * out.width + x;
        if (textured > 0)
          for (int c = 0; c < 3; ++c) out.rgb[p * 3 + c] = sum[c] / static_cast<float>(textured);
        const auto samples = static_cast<float>(ss * ss);
        out.coverage[p] = static_cast<float>(textured) / samples;
        out.filled[p] = static_cast<float>(filled) / samples;
        out.untextured[p] = static_cast<float>(untextured) / samples;
      }
    }
  });
  return out;
}

}  // namespace utx::eval
