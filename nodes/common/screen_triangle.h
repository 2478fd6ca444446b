#pragma once
// A triangle projected into a depth map, with perspective-correct depth. DepthRender rasterises
// with it and CoarseVisibility evaluates a face's depth with it, so a face that won a pixel
// reproduces the rendered depth bit for bit and the depth test needs no slack for its own surface
// beyond the error of the stored codes (nodes/common/depth_codes.h).

#include <cmath>

#include <Eigen/Core>

#include "scene/camera.h"

namespace utx::nodes {

struct ProjectedVertex {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // photo pixel coordinates (COLMAP)
  Eigen::Vector2d q = Eigen::Vector2d::Zero();      // depth-map pixel coordinates (centres at +0.5)
  double z = 0;                                 // camera-z depth
  bool valid = false;                           // in front of the camera and projectable
};

inline ProjectedVertex project_vertex(const scene::Camera& camera, const Eigen::Vector3f& vertex,
                                      const Eigen::Vector2d& scale) {
  const Eigen::Vector3d world = vertex.cast<double>();
  ProjectedVertex out;
  out.z = camera.depth(world);
  Eigen::Vector2d pixel;
  if (out.z > 0 && camera.project(world, pixel)) {
    out.pixel = pixel;
    out.q = pixel.cwiseProduct(scale);
    out.valid = true;
  }
  return out;
}

class ScreenTriangle {
 public:
  ScreenTriangle(const ProjectedVertex& a, const ProjectedVertex& b, const ProjectedVertex& c)
      : q0_(a.q), q1_(b.q), q2_(c.q) {
    const double area2 = cross(q1_ - q0_, q2_ - q0_);
    valid_ = a.valid && b.valid && c.valid && std::abs(area2) > 1e-12;
    if (!valid_) return;
    inv_area2_ = 1.0 / area2;
    // 1/z is affine on screen; its gradient, so that a depth costs two multiply-adds and one
    // division. Taken relative to the first vertex to keep the sum well-conditioned.
    inv_z0_ = 1.0 / a.z;
    const double d1 = 1.0 / b.z - inv_z0_, d2 = 1.0 / c.z - inv_z0_;
    const Eigen::Vector2d e1 = q1_ - q0_, e2 = q2_ - q0_;
    inv_z_gradient_ = Eigen::Vector2d(d1 * e2.y() - d2 * e1.y(), d2 * e1.x() - d1 * e2.x()) * inv_area2_;
  }
  bool valid() const { return valid_; }

  // Barycentric weights of p; all >= 0 inside (either winding).
  Eigen::Vector3d weights(const Eigen::Vector2d& p) const {
    const double w0 = cross(q1_ - p, q2_ - p) * inv_area2_;
    const double w1 = cross(q2_ - p, q0_ - p) * inv_area2_;
    return {w0, w1, 1.0 - w0 - w1};
  }
  // Depth of the triangle's plane at p (extrapolated outside the triangle).
  float depth_at(const Eigen::Vector2d& p) const {
    return static_cast<float>(1.0 / (inv_z0_ + inv_z_gradient_.dot(p - q0_)));
  }

  Eigen::Vector2d min() const { return q0_.cwiseMin(q1_).cwiseMin(q2_); }
  Eigen::Vector2d max() const { return q0_.cwiseMax(q1_).cwiseMax(q2_); }
  double area() const { return 0.5 * std::abs(cross(q1_ - q0_, q2_ - q0_)); }

 private:
  static double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }
  Eigen::Vector2d q0_, q1_, q2_;
  Eigen::Vector2d inv_z_gradient_ = Eigen::Vector2d::Zero();
  double inv_z0_ = 0;
  double inv_area2_ = 0;
  bool valid_ = false;
};

}  // namespace utx::nodes
