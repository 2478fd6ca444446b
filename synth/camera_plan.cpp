#include "synth/camera_plan.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

namespace utx::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPhotoFov = 60.0;
constexpr double kObliqueTilt = 40.0 * kPi / 180.0;  // from nadir

std::string numbered(const char* prefix, std::size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%s_%04zu.png", prefix, index);
  return buffer;
}

const Eigen::Vector3d kDirections[4] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
const char* kDirectionNames[4] = {"+x", "-x", "+y", "-y"};

scene::Camera nadir(const scene::Intrinsics& k, double x, double y, double z) {
  return look_at(k, {x, y, z}, {x, y, z - 1}, {0, 1, 0});
}

scene::Camera oblique(const scene::Intrinsics& k, const Eigen::Vector3d& target, const Eigen::Vector3d& direction,
                      double altitude, double tilt) {
  const Eigen::Vector3d centre = target - direction * altitude * std::tan(tilt) + Eigen::Vector3d(0, 0, altitude);
  return look_at(k, centre, target, {0, 0, 1});
}

}  // namespace

scene::Intrinsics pinhole(int width, int height, double horizontal_fov_deg) {
  scene::Intrinsics k;
  k.model = scene::CameraModel::Pinhole;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 0.5 * width / std::tan(0.5 * horizontal_fov_deg * kPi / 180.0);
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}

scene::Camera look_at(const scene::Intrinsics& intrinsics, const Eigen::Vector3d& centre, const Eigen::Vector3d& target,
                      const Eigen::Vector3d& image_up) {
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d y = -(image_up - image_up.dot(z) * z).normalized();  // image y points down
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d r;
  r.row(0) = x.transpose();
  r.row(1) = y.transpose();
  r.row(2) = z.transpose();
  return scene::Camera(intrinsics, r, -r * centre);
}

double nadir_photo_gsd(const World& world) {
  const Preset& p = world.preset();
  const double spacing = (world.grid().x_max() - world.grid().x_min()) / p.nadir_x;
  // 80% forward overlap along x: the footprint is five spacings wide.
  return 5.0 * spacing / p.width;
}

std::vector<PlannedCamera> plan_photos(const World& world) {
  const Preset& p = world.preset();
  const TileGrid& g = world.grid();
  const scene::Intrinsics k = pinhole(p.width, p.height, kPhotoFov);
  const double extent_x = g.x_max() - g.x_min(), extent_y = g.y_max() - g.y_min();
  const double dx = extent_x / p.nadir_x, dy = extent_y / p.nadir_y;
  const double altitude = nadir_photo_gsd(world) * k.fx;

  std::vector<PlannedCamera> out;
  for (int j = 0; j < p.nadir_y; ++j) {
    for (int i = 0; i < p.nadir_x; ++i) {
      const double x = g.x_min() + (i + 0.5) * dx, y = g.y_min() + (j + 0.5) * dy;
      out.push_back({numbered("photo", out.size()), "nadir", nadir(k, x, y, altitude + world.terrain_height(x, y))});
    }
  }
  const double ox = extent_x / p.oblique_x, oy = extent_y / p.oblique_y;
  for (int j = 0; j < p.oblique_y; ++j) {
    for (int i = 0; i < p.oblique_x; ++i) {
      const double x = g.x_min() + (i + 0.5) * ox, y = g.y_min() + (j + 0.5) * oy;
      const Eigen::Vector3d target(x, y, world.terrain_height(x, y));
      for (int d = 0; d < 4; ++d) {
        out.push_back({numbered("photo", out.size()), std::string("oblique_") + kDirectionNames[d],
                       oblique(k, target, kDirections[d], 0.8 * altitude, kObliqueTilt)});
      }
    }
  }
  return out;
}

std::vector<PlannedCamera> plan_eval_cameras(const World& world) {
  const Preset& p = world.preset();
  const TileGrid& g = world.grid();
  const scene::Intrinsics k = pinhole(p.eval_width, p.eval_height, kPhotoFov);
  const double altitude = p.eval_gsd_ratio * nadir_photo_gsd(world) * k.fx;
  const double s = g.tile_size;
  std::vector<PlannedCamera> out;
  auto add_nadir = [&](const char* kind, double x, double y) {
    out.push_back({numbered("eval", out.size()), kind, nadir(k, x, y, altitude + world.terrain_height(x, y))});
  };
  for (int j = 0; j < g.ny; ++j)
    for (int i = 1; i < g.nx; ++i) add_nadir("border_nadir", g.origin_x + i * s, g.origin_y + (j + 0.5) * s);
  for (int j = 1; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) add_nadir("border_nadir", g.origin_x + (i + 0.5) * s, g.origin_y + j * s);
  for (int j = 1; j < g.ny; ++j)
    for (int i = 1; i < g.nx; ++i) add_nadir("corner_nadir", g.origin_x + i * s, g.origin_y + j * s);
  // Obliques looking across each vertical border from the west and each horizontal one from the south,
  // from twice the nadir height so buildings near the border are in view.
  const double oblique_altitude = 2.0 * altitude;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 1; i < g.nx; ++i) {
      const double x = g.origin_x + i * s, y = g.origin_y + (j + 0.5) * s;
      out.push_back({numbered("eval", out.size()), "border_oblique",
                     oblique(k, {x, y, world.terrain_height(x, y)}, kDirections[0], oblique_altitude, 45.0 * kPi / 180.0)});
    }
  }
  for (int j = 1; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.origin_x + (i + 0.5) * s, y = g.origin_y + j * s;
      out.push_back({numbered("eval", out.size()), "border_oblique",
                     oblique(k, {x, y, world.terrain_height(x, y)}, kDirections[2], oblique_altitude, 45.0 * kPi / 180.0)});
    }
  }
  return out;
}

}  // namespace utx::synth
