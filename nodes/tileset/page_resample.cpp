#include "nodes/tileset/page_resample.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace utx::nodes::tileset {

PageSize png_size(const std::vector<std::uint8_t>& png) {
  // The IHDR chunk follows the 8-byte signature: length, "IHDR", width, height (big-endian).
  if (png.size() < 24 || std::memcmp(png.data(), "\x89PNG\r\n\x1a\n", 8) != 0 || std::memcmp(png.data() + 12, "IHDR", 4) != 0)
    throw std::runtime_error("an atlas page that is not a PNG");
  const auto be32 = [&](std::size_t at) {
    return static_cast<int>((std::uint32_t{png[at]} << 24) | (std::uint32_t{png[at + 1]} << 16) |
                            (std::uint32_t{png[at + 2]} << 8) | std::uint32_t{png[at + 3]});
  };
  return {be32(16), be32(20)};
}

std::vector<std::uint8_t> halve_png(const std::vector<std::uint8_t>& png, int min_side) {
  const PageSize size = png_size(png);
  const int width = std::min(size.width, std::max(min_side, (size.width + 1) / 2));
  const int height = std::min(size.height, std::max(min_side, (size.height + 1) / 2));
  if (width == size.width && height == size.height) return png;
  OIIO::Filesystem::IOMemReader reader(png.data(), png.size());
  OIIO::ImageBuf source("page.png", 0, 0, nullptr, nullptr, &reader);
  if (!source.read(0, 0, true, OIIO::TypeDesc::UINT8))
    throw std::runtime_error("cannot decode an atlas page: " + source.geterror());
  const int channels = source.nchannels();
  OIIO::ImageBuf halved = OIIO::ImageBufAlgo::resize(source, "", 0, OIIO::ROI(0, width, 0, height, 0, 1, 0, channels));
  if (halved.has_error()) throw std::runtime_error("cannot resize an atlas page: " + halved.geterror());
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput writer(encoded);
  halved.set_write_format(OIIO::TypeDesc::UINT8);
  halved.set_write_ioproxy(&writer);
  if (!halved.write("page.png", OIIO::TypeDesc::UINT8, "png"))
    throw std::runtime_error("cannot encode an atlas page: " + halved.geterror());
  return {encoded.begin(), encoded.end()};
}

}  // namespace utx::nodes::tileset
