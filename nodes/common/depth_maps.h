#pragma once
// DepthRender's product: one global depth map per view of camera-z depth, +inf where no surface was
// seen, on disk as a one-channel 16-bit tiled, deflated TIFF of codes (nodes/common/depth_codes.h).
// Pixels are read back through the bounded image cache, never held all at once, and decoded to
// depths on the way out.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "graph/packet.h"
#include "nodes/common/depth_codes.h"
#include "scene/image_store.h"

namespace utx::nodes {

struct DepthMapInfo {
  std::filesystem::path path;
  int width = 0, height = 0;  // pixels of the depth map
  // Depth-map pixel coordinates = photo pixel coordinates (COLMAP convention) times this, per axis.
  Eigen::Vector2d scale = Eigen::Vector2d::Ones();
  DepthCodes codes;  // how its file's 16-bit samples map to depths; codes.max_error() bounds the error
};

struct DepthMaps {
  std::vector<DepthMapInfo> views;  // one per Scene::views entry, same order
  double resolution = 1.0;          // requested size relative to the photos
  float min_depth = std::numeric_limits<float>::infinity();  // over every finite pixel of every map
  float max_depth = 0;
  std::shared_ptr<const scene::ImageStore> images;

  double depth_range() const { return max_depth > min_depth ? double(max_depth) - min_depth : 0.0; }
  // A window of the depth map of `view`, in depth-map pixels, as depths; clipped to the map.
  scene::ImageRegion read(std::uint32_t view, scene::PixelRect rect) const;
  scene::ImageRegion read(std::uint32_t view) const;
};

}  // namespace utx::nodes

UTX_PORT_TYPE(utx::nodes::DepthMaps, "DepthMaps");
