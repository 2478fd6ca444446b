#include "bench/selection_synthetic_scene.h"

#include <cmath>
#include <random>
#include <string>

#include "scene/image_write.h"

namespace utx::bench {
namespace {

constexpr double kGroundSize = 100.0;
constexpr double kCameraHeight = 60.0;
constexpr double kFootprint = 0.9;   // fraction of the ground one photo spans

struct Occluder {
  Eigen::Vector2d center;
  double radius;
  Eigen::Vector3f color;
};

// Ground albedo (linear RGB): smooth variation plus fine detail that only sharp photos resolve.
Eigen::Vector3f ground_color(double x, double y, bool sharp) {
  const double smooth = 0.5 + 0.25 * std::sin(x * 0.11) * std::cos(y * 0.07);
  const double detail = sharp ? 0.12 * std::sin(x * 3.1 + std::sin(y * 0.5)) * std::sin(y * 2.7) : 0.0;
  const double v = std::clamp(smooth + detail, 0.02, 0.98);
  return Eigen::Vector3f(static_cast<float>(v), static_cast<float>(0.8 * v + 0.1), static_cast<float>(0.6 * v + 0.15));
}

}  // namespace

SyntheticScene make_synthetic_scene(const SyntheticSceneSpec& spec, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::mt19937 rng(spec.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  auto world = std::make_shared<scene::Scene>();
  std::vector<std::vector<Occluder>> occluders;
  const int k = spec.cameras_per_side;
  for (int cy = 0; cy < k; ++cy)
    for (int cx = 0; cx < k; ++cx) {
      scene::Intrinsics in;
      in.model = scene::CameraModel::Pinhole;
      in.width = spec.image_width;
      in.height = spec.image_height;
      in.fx = in.fy = spec.image_width * kCameraHeight / (kFootprint * kGroundSize);
      in.cx = spec.image_width / 2.0;
      in.cy = spec.image_height / 2.0;
      const Eigen::Vector3d center((cx + 0.5) * kGroundSize / k, (cy + 0.5) * kGroundSize / k, kCameraHeight);
      Eigen::Matrix3d r;  // looking straight down, image x along world x
      r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
      scene::View view;
      view.name = "photo_" + std::to_string(world->views.size()) + ".png";
      view.image_path = dir / view.name;
      view.camera = scene::Camera(in, r, -r * center);
      world->views.push_back(view);

      std::vector<Occluder> objects;
      for (int o = 0; o < spec.occluders_per_photo; ++o) {
        // Somewhere this photo sees: the moving object is where the photo looks.
        const double half = 0.5 * kFootprint * kGroundSize;
        const Eigen::Vector2d at(center.x() + (unit(rng) * 2 - 1) * half, center.y() + (unit(rng) * 2 - 1) * half * 0.7);
        const Eigen::Vector3f color(static_cast<float>(unit(rng)), static_cast<float>(unit(rng) * 0.3),
                                    static_cast<float>(unit(rng)));
        objects.push_back({at, spec.occluder_radius, color});
      }
      occluders.push_back(std::move(objects));
    }

  // Photos: every third photo is out of focus; exposures differ by up to +-8 %.
  for (std::size_t v = 0; v < world->views.size(); ++v) {
    const scene::Camera& cam = world->views[v].camera;
    const bool sharp = v % 3 != 1;
    const float gain = static_cast<float>(0.92 + 0.16 * unit(rng));
    std::vector<float> pixels(static_cast<std::size_t>(cam.width()) * cam.height() * 3);
    for (int y = 0; y < cam.height(); ++y)
      for (int x = 0; x < cam.width(); ++x) {
        const Eigen::Vector3d dir = cam.unproject_direction({x + 0.5, y + 0.5});
        const double t = -cam.center().z() / dir.z();
        const Eigen::Vector3d p = cam.center() + t * dir;
        Eigen::Vector3f c = ground_color(p.x(), p.y(), sharp) * gain;
        for (const Occluder& o : occluders[v]) {
          const Eigen::Vector2d d = p.head<2>() - o.center;
          if (d.norm() < o.radius) c = std::sin(d.x() * 6.0) > 0 ? o.color : Eigen::Vector3f(0.95f, 0.95f, 0.9f);
        }
        for (int ch = 0; ch < 3; ++ch)
          pixels[(static_cast<std::size_t>(y) * cam.width() + x) * 3 + ch] = std::clamp(c[ch], 0.0f, 1.0f);
      }
    scene::write_image(world->views[v].image_path, cam.width(), cam.height(), 3, pixels, scene::Encoding::Srgb8);
  }

  auto mesh = std::make_shared<scene::TriangleMesh>();
  const int n = spec.grid_squares;
  const double step = kGroundSize / n;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x)
      mesh->vertices.emplace_back(static_cast<float>(x * step), static_cast<float>(y * step), 0.0f);
  auto id = [n](int x, int y) { return static_cast<std::uint32_t>(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      mesh->faces.push_back({id(x, y), id(x + 1, y), id(x + 1, y + 1)});
      mesh->faces.push_back({id(x, y), id(x + 1, y + 1), id(x, y + 1)});
    }

  SyntheticScene out;
  out.candidates.face_offsets.push_back(0);
  for (std::size_t f = 0; f < mesh->num_faces(); ++f) {
    const Eigen::Vector3d centroid = mesh->face_centroid(f);
    for (std::uint32_t v = 0; v < world->views.size(); ++v) {
      const scene::Camera& cam = world->views[v].camera;
      bool inside = true;
      for (int c = 0; c < 3 && inside; ++c) {
        Eigen::Vector2d px;
        inside = cam.project(mesh->vertices[mesh->faces[f][c]].cast<double>(), px) && cam.in_image(px);
      }
      if (!inside) continue;
      const Eigen::Vector3d to_cam = (cam.center() - centroid).normalized();
      nodes::Candidate cand;
      cand.view = v;
      cand.cos_angle = static_cast<float>(to_cam.z());
      cand.depth = static_cast<float>(cam.depth(centroid));
      out.candidates.entries.push_back(cand);
      bool covered = false;
      for (const Occluder& o : occluders[v]) covered |= (centroid.head<2>() - o.center).norm() < o.radius;
      out.occluded.push_back(covered ? 1 : 0);
    }
    out.candidates.face_offsets.push_back(static_cast<std::uint32_t>(out.candidates.entries.size()));
  }

  out.scene.scene = world;
  out.scene.images = std::make_shared<scene::ImageStore>();
  out.tile.id = "synthetic";
  out.tile.mesh = mesh;
  for (std::uint32_t v = 0; v < world->views.size(); ++v) out.tile.views.push_back(v);
  return out;
}

}  // namespace utx::bench
