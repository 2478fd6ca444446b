#pragma once
// The exact visibility test of a surface point towards a camera, for a tile job that holds only
// its own mesh: Embree against the tile's mesh for the whole segment, the SceneIndex for the part
// of the segment outside the tile's box (the rest of the scene).

#include <Eigen/Core>

#include "scene/index/scene_index.h"
#include "scene/mesh.h"
#include "scene/raycaster.h"

namespace utx::scene {

struct SegmentOcclusionOptions {
  // The index marks voxels around every surface, the point's own surface included (and the
  // neighbour tile's slightly different copy of it in the overlap): index hits closer to the point
  // than this many voxels, divided by the cosine of the viewing angle, are ignored.
  double index_skip_voxels = 2.0;
  // Own-mesh hits closer than this fraction of the segment length are the point's own face.
  double self_hit_fraction = 1e-4;
};

class SegmentOcclusion {
 public:
  // tile_mesh and index may be null (that part of the test is skipped). tile_box: the region the
  // tile mesh stands for; the index is only asked about the segment outside it. An empty box
  // means the index is asked about the whole segment.
  SegmentOcclusion(const RayCaster* tile_mesh, Box3 tile_box, const SceneIndex* index,
                   SegmentOcclusionOptions options = {});

  // True when something lies between `point` and `camera_centre`. cos_angle: cosine between the
  // surface normal and the direction to the camera (1 when unknown), used to widen the index skip
  // at grazing angles.
  bool occluded(const Eigen::Vector3d& point, const Eigen::Vector3d& camera_centre, double cos_angle = 1.0) const;
  bool occluded_by_tile(const Eigen::Vector3d& point, const Eigen::Vector3d& camera_centre) const;
  bool occluded_by_index(const Eigen::Vector3d& point, const Eigen::Vector3d& camera_centre, double cos_angle) const;

 private:
  const RayCaster* tile_mesh_;
  Box3 tile_box_;
  const SceneIndex* index_;
  SegmentOcclusionOptions options_;
};

}  // namespace utx::scene
