#include "nodes/common/depth_maps.h"

#include <stdexcept>
#include <string>

namespace utx::nodes {

scene::ImageRegion DepthMaps::read(std::uint32_t view, scene::PixelRect rect) const {
  if (view >= views.size())
    throw std::out_of_range("DepthMaps: view " + std::to_string(view) + " out of range (" +
                            std::to_string(views.size()) + " depth maps)");
  if (images == nullptr) throw std::logic_error("DepthMaps: no image store to read depth maps through");
  return images->read_channel(views[view].path, rect);
}

scene::ImageRegion DepthMaps::read(std::uint32_t view) const {
  const DepthMapInfo& info = views.at(view);
  return read(view, scene::PixelRect{0, 0, info.width, info.height});
}

}  // namespace utx::nodes
