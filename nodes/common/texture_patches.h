#pragma once
// Texture patches (connected faces with the same view) and their per-vertex colour adjustments.
// VertexAdjust fills the boundary vertices; MVCInterpolate fills the inner ones.

#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "graph/packet.h"

namespace utx::nodes {

struct TexturePatch {
  std::int32_t view = -1;               // the patch's photo (never kNoView: untextured faces form no patch)
  std::vector<std::uint32_t> faces;     // tile face indices
  std::vector<std::uint32_t> vertices;  // tile vertex indices used by the patch, sorted ascending
  // Per patch vertex: 1 where the adjustment is given (a patch-boundary vertex with a colour
  // target), 0 where MVCInterpolate derives it from the given ones (inner vertices, and boundary
  // vertices VertexAdjust found no target for).
  std::vector<std::uint8_t> boundary;
  // Per patch vertex, in the model of TexturePatches::model: linear RGB to add to the photo's
  // colour, or the natural log of a per-channel gain. A vertex shared by several patches has one
  // adjustment in each.
  std::vector<Eigen::Vector3f> adjustment;
  // Index of a tile vertex in `vertices`, or -1 (binary search; vertices is sorted).
  std::int64_t local_index(std::uint32_t tile_vertex) const;
};

// How an adjustment changes a photo's colour. Offset: colour + a (the paper's equation 1).
// LogGain: colour * exp(a) per channel, the model of an exposure or white-balance difference
// between photos; interpolated in the log domain, so a gain measured on a bright road also fits
// the dark grass beside it, where an offset measured on the road would overshoot.
enum class AdjustmentModel { Offset, LogGain };

inline Eigen::Vector3f apply_adjustment(const Eigen::Vector3f& colour, const Eigen::Vector3f& adjustment,
                                        AdjustmentModel model) {
  if (model == AdjustmentModel::Offset) return colour + adjustment;
  return colour.cwiseProduct(adjustment.array().exp().matrix());
}

struct TexturePatches {
  std::vector<TexturePatch> patches;
  std::vector<std::uint32_t> face_patch;  // per tile face: patch index, or UINT32_MAX if untextured
  bool adjustments_complete = false;      // true once every vertex (inner ones too) has its adjustment
  AdjustmentModel model = AdjustmentModel::Offset;
};

inline std::int64_t TexturePatch::local_index(std::uint32_t tile_vertex) const {
  auto it = std::lower_bound(vertices.begin(), vertices.end(), tile_vertex);
  return (it != vertices.end() && *it == tile_vertex) ? static_cast<std::int64_t>(it - vertices.begin()) : -1;
}

}  // namespace utx::nodes

UTX_PORT_TYPE(utx::nodes::TexturePatches, "TexturePatches");
