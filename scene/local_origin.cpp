#include "scene/local_origin.h"

#include <cmath>

namespace utx::scene {

Eigen::Vector3d choose_local_origin(const Box3& scene_box) {
  if (scene_box.empty()) return Eigen::Vector3d::Zero();
  const double reach = scene_box.min.cwiseAbs().cwiseMax(scene_box.max.cwiseAbs()).maxCoeff();
  if (reach <= kLocalFrameReach) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d centre = scene_box.center();
  Eigen::Vector3d origin;
  for (int a = 0; a < 3; ++a) origin[a] = std::round(centre[a] / kLocalOriginStep) * kLocalOriginStep;
  return origin;
}

}  // namespace utx::scene
