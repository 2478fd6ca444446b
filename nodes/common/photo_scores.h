#pragma once
// PhotoConsistency's verdict on each candidate pair, aligned entry by entry with Candidates.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "graph/packet.h"

namespace utx::nodes {

struct PhotoScores {
  // Data term per Candidates entry: higher is better (gradient-magnitude integral over the face's
  // projection, or projected area, depending on the node's parameter). Non-negative.
  std::vector<float> quality;
  // Mean linear colour of the face's projection in that view.
  std::vector<Eigen::Vector3f> mean_color;
  // 1 when the photo-consistency test rejected the view for the face (moving object, wrong photo).
  std::vector<std::uint8_t> outlier;
};

}  // namespace utx::nodes

UTX_PORT_TYPE(utx::nodes::PhotoScores, "PhotoScores");
