#include "scene/tile_box_reach.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace utx::scene {

TileBoxReach tile_box_reach(const Box3& box, const Box3& mesh_bounds) {
  constexpr double kAllowedShareOfTheLongestSide = 0.25;
  TileBoxReach reach;
  reach.allowed = kAllowedShareOfTheLongestSide * box.size().maxCoeff();
  if (mesh_bounds.empty()) return reach;
  // The box is in double, the vertices were rounded to floats in the local frame.
  const double rounding = std::numeric_limits<float>::epsilon() *
                          std::max({1.0, box.min.cwiseAbs().maxCoeff(), box.max.cwiseAbs().maxCoeff()});
  const Eigen::Vector3d below = (box.min - mesh_bounds.min).cwiseMax(0.0);
  const Eigen::Vector3d above = (mesh_bounds.max - box.max).cwiseMax(0.0);
  const double beyond = std::max(below.maxCoeff(), above.maxCoeff());
  // NaN (a mesh the readers let through with a non-finite bound) counts as infinitely far.
  if (std::isnan(beyond)) {
    reach.beyond = std::numeric_limits<double>::infinity();
  } else {
    reach.beyond = beyond > rounding ? beyond : 0.0;
  }
  return reach;
}

}  // namespace utx::scene
