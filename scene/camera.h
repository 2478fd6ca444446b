#pragma once
// Calibrated pinhole cameras with radial/tangential distortion applied on the fly.
//
// Conventions used everywhere inside utexgen (docs/conventions.md):
// - pixel coordinates are COLMAP's: the centre of the top-left pixel is (0.5, 0.5), x right, y down;
//   pixel (i, j) covers [i, i+1) x [j, j+1);
// - poses are world-to-camera: x_cam = R * x_world + t; the camera looks along +z, y down;
// - world units are the scene's (metres for real data).

#include <string>

#include <Eigen/Core>

namespace utx::scene {

enum class CameraModel { SimplePinhole, Pinhole, SimpleRadial, Radial, OpenCV };

const char* to_string(CameraModel model);                     // COLMAP's name, e.g. "SIMPLE_RADIAL"
bool camera_model_from_string(const std::string& name, CameraModel& out);

struct Intrinsics {
  CameraModel model = CameraModel::Pinhole;
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0;  // unused coefficients stay 0

  // Normalised image-plane coordinates (x/z, y/z) -> distorted normalised coordinates.
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted) const;
  // Inverse of distort() by Newton iterations.
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted) const;
  bool has_distortion() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0; }
};

class Camera {
 public:
  Camera() = default;
  Camera(Intrinsics intrinsics, Eigen::Matrix3d world_to_cam_rotation, Eigen::Vector3d world_to_cam_translation);

  const Intrinsics& intrinsics() const { return intrinsics_; }
  const Eigen::Matrix3d& rotation() const { return R_; }     // world -> camera
  const Eigen::Vector3d& translation() const { return t_; }  // world -> camera
  const Eigen::Vector3d& center() const { return center_; }  // camera centre in world coordinates
  int width() const { return intrinsics_.width; }
  int height() const { return intrinsics_.height; }

  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const { return R_ * world + t_; }
  // Depth along the optical axis (camera z).
  double depth(const Eigen::Vector3d& world) const { return R_.row(2).dot(world) + t_.z(); }

  // World point -> pixel (COLMAP convention), distortion applied. False if the point is not in
  // front of the camera (z <= 0). The pixel may lie outside the image.
  bool project(const Eigen::Vector3d& world, Eigen::Vector2d& pixel) const;
  // Pixel -> unit ray direction in world coordinates (distortion removed).
  Eigen::Vector3d unproject_direction(const Eigen::Vector2d& pixel) const;
  bool in_image(const Eigen::Vector2d& pixel, double margin = 0) const {
    return pixel.x() >= margin && pixel.y() >= margin && pixel.x() <= width() - margin &&
           pixel.y() <= height() - margin;
  }

 private:
  Intrinsics intrinsics_;
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
};

}  // namespace utx::scene
