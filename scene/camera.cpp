#include "scene/camera.h"

#include <cmath>

#include <Eigen/Dense>

namespace utx::scene {

const char* to_string(CameraModel model) {
  switch (model) {
    case CameraModel::SimplePinhole: return "SIMPLE_PINHOLE";
    case CameraModel::Pinhole: return "PINHOLE";
    case CameraModel::SimpleRadial: return "SIMPLE_RADIAL";
    case CameraModel::Radial: return "RADIAL";
    case CameraModel::OpenCV: return "OPENCV";
  }
  return "UNKNOWN";
}

bool camera_model_from_string(const std::string& name, CameraModel& out) {
  for (CameraModel m : {CameraModel::SimplePinhole, CameraModel::Pinhole, CameraModel::SimpleRadial,
                        CameraModel::Radial, CameraModel::OpenCV}) {
    if (name == to_string(m)) {
      out = m;
      return true;
    }
  }
  return false;
}

// COLMAP's distortion: radial = k1 r^2 + k2 r^4 on normalised coordinates; OPENCV adds the
// tangential terms. Models without a coefficient keep it at zero, so one formula serves all five.
Eigen::Vector2d Intrinsics::distort(const Eigen::Vector2d& p) const {
  const double u = p.x(), v = p.y();
  const double u2 = u * u, v2 = v * v, uv = u * v, r2 = u2 + v2;
  const double radial = k1 * r2 + k2 * r2 * r2;
  const double du = u * radial + 2 * p1 * uv + p2 * (r2 + 2 * u2);
  const double dv = v * radial + 2 * p2 * uv + p1 * (r2 + 2 * v2);
  return {u + du, v + dv};
}

Eigen::Vector2d Intrinsics::undistort(const Eigen::Vector2d& distorted) const {
  if (!has_distortion()) return distorted;
  Eigen::Vector2d p = distorted;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double u = p.x(), v = p.y();
    const double u2 = u * u, v2 = v * v, r2 = u2 + v2;
    const double radial = k1 * r2 + k2 * r2 * r2;
    const double dradial_dr2 = k1 + 2 * k2 * r2;
    // Jacobian of distort() at p, written out from the formula above.
    Eigen::Matrix2d J;
    J(0, 0) = 1 + radial + u * dradial_dr2 * 2 * u + 2 * p1 * v + p2 * 6 * u;
    J(0, 1) = u * dradial_dr2 * 2 * v + 2 * p1 * u + p2 * 2 * v;
    J(1, 0) = v * dradial_dr2 * 2 * u + 2 * p2 * v + p1 * 2 * u;
    J(1, 1) = 1 + radial + v * dradial_dr2 * 2 * v + 2 * p2 * u + p1 * 6 * v;
    const Eigen::Vector2d residual = distort(p) - distorted;
    const double det = J.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-15) break;
    const Eigen::Vector2d step = J.inverse() * residual;
    p -= step;
    if (step.squaredNorm() < 1e-24) break;
  }
  return p;
}

Camera::Camera(Intrinsics intrinsics, Eigen::Matrix3d world_to_cam_rotation, Eigen::Vector3d world_to_cam_translation)
    : intrinsics_(intrinsics), R_(world_to_cam_rotation), t_(world_to_cam_translation) {
  center_ = -R_.transpose() * t_;
}

bool Camera::project(const Eigen::Vector3d& world, Eigen::Vector2d& pixel) const {
  const Eigen::Vector3d c = to_camera(world);
  if (!(c.z() > 0)) return false;
  const Eigen::Vector2d d = intrinsics_.distort(Eigen::Vector2d(c.x() / c.z(), c.y() / c.z()));
  pixel = {intrinsics_.fx * d.x() + intrinsics_.cx, intrinsics_.fy * d.y() + intrinsics_.cy};
  return true;
}

Eigen::Vector3d Camera::unproject_direction(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d d((pixel.x() - intrinsics_.cx) / intrinsics_.fx, (pixel.y() - intrinsics_.cy) / intrinsics_.fy);
  const Eigen::Vector2d n = intrinsics_.undistort(d);
  return (R_.transpose() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
}

}  // namespace utx::scene
