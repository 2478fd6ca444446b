#include "nodes/tileset/page_resample.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>
#include <stdexcept>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "scene/image_write.h"
#include "scene/png_reader.h"
#include "scene/png_writer.h"
#include "scene/srgb8_to_linear.h"

namespace utx::nodes::tileset {
namespace {

bool is_png(const std::vector<std::uint8_t>& b) { return b.size() >= 8 && std::memcmp(b.data(), "\x89PNG\r\n\x1a\n", 8) == 0; }
bool is_jpeg(const std::vector<std::uint8_t>& b) { return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF; }

// The level Bake writes its PNG pages at (nodes/bake/bake_tile.cpp).
constexpr int kPngLevel = 1;

// OIIO picks the reader by the name's extension.
const char* name_for(const std::vector<std::uint8_t>& page) { return page_mime_type(page) == "image/png" ? "page.png" : "page.jpg"; }

// Each texel of the halved page is the mean, in linear light, of the 2 x 2 texels it covers (two or
// one at an odd edge, or along a side that keeps its size): a mip level's box filter, which is
// what halving needs, at a fraction of the cost of OIIO's general resampling filter.
std::vector<std::uint8_t> box_halved(const DecodedPage& page, int out_width, int out_height) {
  constexpr int channels = 3;
  const std::uint8_t* source = page.srgb8.data();
  const int width = page.width, height = page.height;
  const std::array<float, 256>& linear = scene::srgb8_to_linear_table();
  const int step_x = out_width == width ? 1 : 2, step_y = out_height == height ? 1 : 2;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(out_width) * out_height * channels);
  for (int y = 0; y < out_height; ++y)
    for (int x = 0; x < out_width; ++x)
      for (int c = 0; c < channels; ++c) {
        float sum = 0;
        int count = 0;
        for (int sy = y * step_y; sy < std::min(height, (y + 1) * step_y); ++sy)
          for (int sx = x * step_x; sx < std::min(width, (x + 1) * step_x); ++sx, ++count)
            sum += linear[source[(static_cast<std::size_t>(sy) * width + sx) * channels + c]];
        out[(static_cast<std::size_t>(y) * out_width + x) * channels + c] = scene::srgb8_from_linear(sum / static_cast<float>(count));
      }
  return out;
}

}  // namespace

std::string page_mime_type(const std::vector<std::uint8_t>& page) {
  if (is_png(page)) return "image/png";
  if (is_jpeg(page)) return "image/jpeg";
  throw std::runtime_error("an atlas page that is neither PNG nor JPEG");
}

PageSize page_size(const std::vector<std::uint8_t>& page) {
  if (is_png(page) && page.size() >= 24 && std::memcmp(page.data() + 12, "IHDR", 4) == 0) {
    // The IHDR chunk follows the 8-byte signature: length, "IHDR", width, height (big-endian).
    const auto be32 = [&](std::size_t at) {
      return static_cast<int>((std::uint32_t{page[at]} << 24) | (std::uint32_t{page[at + 1]} << 16) |
                              (std::uint32_t{page[at + 2]} << 8) | std::uint32_t{page[at + 3]});
    };
    return {be32(16), be32(20)};
  }
  if (is_jpeg(page)) {
    // Markers from the start: the first start-of-frame (SOFn other than DHT, JPG, DAC) holds
    // precision, height and width (big-endian).
    std::size_t at = 2;
    while (at + 9 < page.size()) {
      if (page[at] != 0xFF) break;
      const std::uint8_t marker = page[at + 1];
      const std::size_t length = (std::size_t{page[at + 2]} << 8) | page[at + 3];
      if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC)
        return {static_cast<int>((page[at + 7] << 8) | page[at + 8]), static_cast<int>((page[at + 5] << 8) | page[at + 6])};
      at += 2 + length;
    }
  }
  throw std::runtime_error("an atlas page whose size cannot be read");
}

DecodedPage decode_page(const std::vector<std::uint8_t>& page) {
  // Bake's PNG pages (8-bit RGB) through the project's reader, several times faster than libpng
  // through OpenImageIO; anything it does not take goes to OpenImageIO.
  if (is_png(page))
    if (std::optional<scene::PngReader> png = scene::PngReader::parse(page, "atlas page");
        png && png->sample_bytes() == 1 && png->channels() >= 3) {
      png->decode();
      DecodedPage out;
      out.width = png->width();
      out.height = png->height();
      out.srgb8.resize(static_cast<std::size_t>(out.width) * out.height * 3);
      const int channels = png->channels();
      for (int y = 0; y < out.height; ++y) {
        const std::uint8_t* row = png->row(y);
        std::uint8_t* to = &out.srgb8[static_cast<std::size_t>(y) * out.width * 3];
        if (channels == 3) std::memcpy(to, row, static_cast<std::size_t>(out.width) * 3);
        else
          for (int x = 0; x < out.width; ++x) std::memcpy(to + 3 * x, row + channels * x, 3);
      }
      return out;
    }
  // Decoded through an ImageInput of our own: an ImageBuf opened by name would go through OIIO's
  // shared ImageCache, where every page is "page.png" and pages of other threads would collide.
  OIIO::Filesystem::IOMemReader reader(const_cast<std::uint8_t*>(page.data()), page.size());
  auto input = OIIO::ImageInput::open(name_for(page), nullptr, &reader);
  if (!input) throw std::runtime_error("cannot decode an atlas page: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = input->spec();
  const int source_channels = spec.nchannels;
  if (spec.width <= 0 || spec.height <= 0 || source_channels <= 0) throw std::runtime_error("an atlas page without texels");
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(spec.width) * spec.height * source_channels);
  if (!input->read_image(0, 0, 0, source_channels, OIIO::TypeDesc::UINT8, pixels.data()))
    throw std::runtime_error("cannot decode an atlas page: " + input->geterror());
  input->close();
  DecodedPage out;
  out.width = spec.width;
  out.height = spec.height;
  out.srgb8.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  // Pages are opaque RGB (glTF's opaque mode ignores alpha); a grey page repeats its channel.
  for (std::size_t t = 0; t < static_cast<std::size_t>(out.width) * out.height; ++t)
    for (int c = 0; c < 3; ++c) out.srgb8[t * 3 + c] = pixels[t * source_channels + std::min(c, source_channels - 1)];
  return out;
}

DecodedPage halved(const DecodedPage& page) {
  DecodedPage out;
  out.width = (page.width + 1) / 2;
  out.height = (page.height + 1) / 2;
  out.srgb8 = box_halved(page, out.width, out.height);
  return out;
}

std::vector<std::uint8_t> encode_page(const std::vector<std::uint8_t>& srgb8, int width, int height, int jpeg_quality,
                                      JpegChroma chroma) {
  if (jpeg_quality <= 0) {
    try {
      return scene::encode_png8(width, height, 3, srgb8, kPngLevel);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("cannot encode an atlas page: ") + e.what());
    }
  }
  OIIO::ImageBuf image(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8), const_cast<std::uint8_t*>(srgb8.data()));
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput writer(encoded);  // outlives the buffer that writes through it
  image.set_write_format(OIIO::TypeDesc::UINT8);
  image.set_write_ioproxy(&writer);
  image.specmod().attribute("Compression", "jpeg:" + std::to_string(std::min(jpeg_quality, 100)));
  image.specmod().attribute("jpeg:subsampling", chroma == JpegChroma::full ? "4:4:4" : "4:2:0");
  if (!image.write("page.jpg", OIIO::TypeDesc::UINT8, "jpeg"))
    throw std::runtime_error("cannot encode an atlas page: " + image.geterror());
  return {encoded.begin(), encoded.end()};
}

std::vector<std::uint8_t> halve_page(const std::vector<std::uint8_t>& page, int min_side, int jpeg_quality, JpegChroma chroma) {
  const PageSize size = page_size(page);
  const int width = std::min(size.width, std::max(min_side, (size.width + 1) / 2));
  const int height = std::min(size.height, std::max(min_side, (size.height + 1) / 2));
  const bool jpeg = jpeg_quality > 0;
  if (width == size.width && height == size.height && (page_mime_type(page) == "image/jpeg") == jpeg) return page;
  DecodedPage source = decode_page(page);
  // Halving (or keeping a side) is a box filter; only a page held at min_side takes another ratio.
  const bool halves = (width == size.width || width == (size.width + 1) / 2) &&
                      (height == size.height || height == (size.height + 1) / 2);
  if (halves) {
    const std::vector<std::uint8_t> box = box_halved(source, width, height);
    return encode_page(box, width, height, jpeg_quality, chroma);
  }
  const OIIO::ImageBuf full(OIIO::ImageSpec(source.width, source.height, 3, OIIO::TypeDesc::UINT8), source.srgb8.data());
  OIIO::ImageBuf resized = OIIO::ImageBufAlgo::resize(full, "", 0, OIIO::ROI(0, width, 0, height, 0, 1, 0, 3));
  if (resized.has_error()) throw std::runtime_error("cannot resize an atlas page: " + resized.geterror());
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * 3);
  if (!resized.get_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, 3), OIIO::TypeDesc::UINT8, pixels.data()))
    throw std::runtime_error("cannot resize an atlas page: " + resized.geterror());
  return encode_page(pixels, width, height, jpeg_quality, chroma);
}

}  // namespace utx::nodes::tileset
