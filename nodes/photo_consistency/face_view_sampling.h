#pragma once
// For every candidate pair (face, view) of a tile: the face's projected area, the integral of the
// Sobel gradient magnitude over its projection, and its mean colour. Work goes view by view (in
// parallel): each photo's region under the tile is read once and its gradient computed once.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "graph/interrupter.h"
#include "nodes/common/candidates.h"
#include "nodes/common/run_inputs.h"
#include "scene/mesh.h"

namespace utx::nodes {

struct FaceViewSamples {  // aligned with Candidates::entries
  std::vector<float> projected_area;     // pixels^2, whole triangle (also the part outside the photo)
  std::vector<float> gradient_integral;  // over the covered pixels inside the photo
  std::vector<Eigen::Vector3f> mean_color;
  std::vector<std::uint8_t> usable;      // 0: the face projects behind the camera or outside the photo
  std::size_t pixels_read = 0;           // over all views: the cost of the image reads
};

// `interrupter` is asked before each view (from the worker threads) and may throw graph::Cancelled.
FaceViewSamples sample_face_views(const SceneContext& scene, const scene::TriangleMesh& mesh,
                                  const Candidates& candidates, const graph::Interrupter& interrupter);

}  // namespace utx::nodes
