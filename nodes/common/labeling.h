#pragma once
// GraphCutSelect's result: one view per face.

#include <cstdint>
#include <vector>

#include "graph/packet.h"

namespace utx::nodes {

inline constexpr std::int32_t kNoView = -1;  // face left untextured: it had no usable candidate

struct Labeling {
  std::vector<std::int32_t> face_view;  // index into Scene::views, or kNoView
  double energy = 0;                    // final MRF energy (data + smoothness)
  std::size_t patches = 0;              // connected components of equal label
  std::size_t untextured_faces = 0;
};

}  // namespace utx::nodes

UTX_PORT_TYPE(utx::nodes::Labeling, "Labeling");
