#include "scene/index/segment_occlusion.h"

#include <algorithm>
#include <cmath>

namespace utx::scene {
namespace {

// Parameter where the ray o + t d (t >= 0) leaves the box, 0 when o is already outside.
double exit_parameter(const Box3& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  if (!box.contains(o)) return 0.0;
  double t_exit = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) t_exit = std::min(t_exit, (box.max[a] - o[a]) / d[a]);
    if (d[a] < 0) t_exit = std::min(t_exit, (box.min[a] - o[a]) / d[a]);
  }
  return t_exit;
}

}  // namespace

SegmentOcclusion::SegmentOcclusion(const RayCaster* tile_mesh, Box3 tile_box, const SceneIndex* index,
                                   SegmentOcclusionOptions options)
    : tile_mesh_(tile_mesh), tile_box_(tile_box), index_(index), options_(options) {}

bool SegmentOcclusion::occluded_by_tile(const Eigen::Vector3d& point, const Eigen::Vector3d& camera_centre) const {
  if (tile_mesh_ == nullptr) return false;
  const Eigen::Vector3d to_camera = camera_centre - point;
  const double length = to_camera.norm();
  if (!(length > 0)) return false;
  const Eigen::Vector3f direction = (to_camera / length).cast<float>();
  return tile_mesh_->occluded(point.cast<float>(), direction, static_cast<float>(length * options_.self_hit_fraction),
                              static_cast<float>(length));
}

bool SegmentOcclusion::occluded_by_index(const Eigen::Vector3d& point, const Eigen::Vector3d& camera_centre,
                                         double cos_angle) const {
  if (index_ == nullptr || index_->empty()) return false;
  const Eigen::Vector3d to_camera = camera_centre - point;
  const double length = to_camera.norm();
  if (!(length > 0)) return false;
  const Eigen::Vector3d direction = to_camera / length;
  const double skip = options_.index_skip_voxels * index_->voxel_size() / std::max(std::abs(cos_angle), 0.2);
  const double t_start = std::max(skip, tile_box_.empty() ? 0.0 : exit_parameter(tile_box_, point, direction));
  if (t_start >= length) return false;
  return index_->blocked(point.cast<float>(), direction.cast<float>(), static_cast<float>(t_start),
                         static_cast<float>(length));
}

bool SegmentOcclusion::occluded(const Eigen::Vector3d& point, const Eigen::Vector3d& camera_centre,
                                double cos_angle) const {
  return occluded_by_tile(point, camera_centre) || occluded_by_index(point, camera_centre, cos_angle);
}

}  // namespace utx::scene
