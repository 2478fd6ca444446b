#include "nodes/common/depth_maps.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace utx::nodes {

scene::ImageRegion DepthMaps::read(std::uint32_t view, scene::PixelRect rect) const {
  if (view >= views.size())
    throw std::out_of_range("DepthMaps: view " + std::to_string(view) + " out of range (" +
                            std::to_string(views.size()) + " depth maps)");
  if (images == nullptr) throw std::logic_error("DepthMaps: no image store to read depth maps through");
  const DepthMapInfo& info = views[view];
  const scene::ImageRegion stored = images->read_channel(info.path, rect);
  // The store hands 16-bit samples over normalised to [0, 1]; the code is exactly recovered.
  std::vector<float> depth(stored.data().size());
  for (std::size_t i = 0; i < depth.size(); ++i)
    depth[i] = info.codes.decode(static_cast<std::uint16_t>(std::lround(std::clamp(stored.data()[i], 0.0f, 1.0f) * 65535.0f)));
  return scene::ImageRegion(stored.rect(), 1, std::move(depth));
}

scene::ImageRegion DepthMaps::read(std::uint32_t view) const {
  const DepthMapInfo& info = views.at(view);
  return read(view, scene::PixelRect{0, 0, info.width, info.height});
}

}  // namespace utx::nodes
