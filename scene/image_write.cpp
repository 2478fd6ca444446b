#include "scene/image_write.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <string>
#include <system_error>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "core/atomic_file.h"
#include "scene/image_store.h"
#include "scene/png_writer.h"

namespace utx::scene {
namespace {

// libpng's PNG_FILTER_UP, which OIIO's "png:filter" passes on to png_set_filter.
constexpr int kPngFilterUp = 0x20;

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& why) {
  throw ImageError("image '" + path.string() + "': cannot write (" + why + ")");
}

// An image already encoded in memory, through the checked atomic writer.
void write_encoded(const std::filesystem::path& path, const std::uint8_t* bytes, std::size_t size) {
  try {
    core::write_file_atomically(path, [&](std::ostream& file) {
      file.write(reinterpret_cast<const char*>(bytes), static_cast<std::streamsize>(size));
    });
  } catch (const core::FileWriteError& e) {
    throw ImageError(e.what());
  }
}

}  // namespace

namespace {

std::uint8_t srgb8_by_formula(float linear) {
  return static_cast<std::uint8_t>(linear_to_srgb(std::clamp(linear, 0.0f, 1.0f)) * 255.0f + 0.5f);
}

// The code is a step function of the linear value, so it is found from the 255 values where it
// steps (found once by bisection over the floats, so each step is where the formula steps) instead
// of a pow per channel: the same bytes at a fraction of the cost, which matters for atlas pages.
class Srgb8Steps {
 public:
  Srgb8Steps() {
    for (int code = 1; code < 256; ++code) {
      // The smallest float in [0, 1] whose code is at least `code`; floats of one sign order
      // like their bit patterns.
      std::uint32_t lo = 0, hi = std::bit_cast<std::uint32_t>(1.0f);
      while (lo < hi) {
        const std::uint32_t mid = lo + (hi - lo) / 2;
        if (srgb8_by_formula(std::bit_cast<float>(mid)) >= code) hi = mid;
        else lo = mid + 1;
      }
      step_[code] = std::bit_cast<float>(lo);
    }
    step_[0] = 0.0f;
    for (int b = 0; b < kBuckets; ++b) {
      const float start = static_cast<float>(b) / kBuckets;
      int code = 0;
      while (code < 255 && step_[code + 1] <= start) ++code;
      bucket_code_[b] = static_cast<std::uint8_t>(code);
    }
  }
  std::uint8_t operator()(float linear) const {
    if (!(linear > 0.0f)) return 0;  // NaN too
    if (linear >= 1.0f) return 255;
    int code = bucket_code_[static_cast<int>(linear * kBuckets)];
    while (code < 255 && linear >= step_[code + 1]) ++code;
    return static_cast<std::uint8_t>(code);
  }

 private:
  static constexpr int kBuckets = 4096;
  float step_[256] = {};
  std::uint8_t bucket_code_[kBuckets] = {};
};

}  // namespace

std::uint8_t srgb8_from_linear(float linear) {
  static const Srgb8Steps steps;
  return steps(linear);
}

namespace {

// Maps of codes (write_code_map): no colour space, tiled and compressed.
constexpr int kCodeMapTile = 64;

// Tile by tile, each a full tile: the writer would fill the part of an edge tile beyond the image
// from memory it never initialised (files of the same pixels then differ, in size too). Filled
// here with the nearest pixel inside, which deflates to next to nothing.
bool write_code_tiles(OIIO::ImageOutput& out, int width, int height, const std::uint16_t* codes) {
  std::vector<std::uint16_t> tile(static_cast<std::size_t>(kCodeMapTile) * kCodeMapTile);
  for (int y0 = 0; y0 < height; y0 += kCodeMapTile)
    for (int x0 = 0; x0 < width; x0 += kCodeMapTile) {
      for (int ty = 0; ty < kCodeMapTile; ++ty) {
        const std::size_t row = static_cast<std::size_t>(std::min(y0 + ty, height - 1)) * width;
        for (int tx = 0; tx < kCodeMapTile; ++tx)
          tile[static_cast<std::size_t>(ty) * kCodeMapTile + tx] = codes[row + std::min(x0 + tx, width - 1)];
      }
      if (!out.write_tile(x0, y0, 0, OIIO::TypeDesc::UINT16, tile.data())) return false;
    }
  return true;
}

void write_typed(const std::filesystem::path& path, int width, int height, int channels, OIIO::TypeDesc type,
                 const void* data, Encoding encoding, const Srgb8Compression& compression = {},
                 bool code_map = false) {
  auto out = OIIO::ImageOutput::create(path.string());  // format from the target's extension
  if (!out) fail(path, "no writer for this extension: " + OIIO::geterror());
  OIIO::ImageSpec spec(width, height, channels, type);
  if (encoding != Encoding::LinearFloat && !code_map) spec.attribute("oiio:ColorSpace", "sRGB");
  const std::string format = out->format_name();
  if (code_map) {
    if (format != "tiff") fail(path, "a map of codes is written as TIFF (.tif), not " + format);
    // OIIO's TIFF writer adds the horizontal predictor to deflate for integer samples.
    spec.attribute("compression", "zip");
    spec.tile_width = spec.tile_height = kCodeMapTile;
  }
  // Stated rather than left to the library default, so photos written here have a known quality.
  if (format == "jpeg") spec.attribute("Compression", "jpeg:" + std::to_string(std::clamp(compression.jpeg_quality, 1, 100)));
  // Level 3 instead of zlib's 6 by default: much faster for files a few per cent larger. Bake's
  // pages do not come here (scene/png_writer.h).
  if (format == "png") {
    spec.attribute("png:compressionLevel", std::clamp(compression.png_level, 0, 9));
    if (compression.png_up_filter_only) spec.attribute("png:filter", kPngFilterUp);
  }
  if (format == "openexr") {
    // Float maps (depth maps) are read back window by window many times: tiles, so a window reads
    // only what it covers, and no compression, since inflating them dominated those reads.
    spec.attribute("compression", "none");
    spec.tile_width = spec.tile_height = 64;
  }
  if (channels == 2 || channels == 4) {
    spec.alpha_channel = channels - 1;
    // Our colour is never premultiplied; without this the PNG writer divides it by alpha.
    spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  // Encoded in memory, then written through the checked atomic writer: a failed write is then an
  // error naming the cause, never a partial file, and never reaches the EXR library, whose tiled
  // writer deadlocks when a write fails with zero worker threads (a full disk hung the process).
  const auto write_pixels = [&] {
    return code_map ? write_code_tiles(*out, width, height, static_cast<const std::uint16_t*>(data))
                    : out->write_image(type, data);
  };
  OIIO::Filesystem::IOVecOutput memory;
  if (out->supports("ioproxy") && out->set_ioproxy(&memory)) {
    const bool ok = out->open(path.string(), spec) && write_pixels() && out->close();
    if (!ok) fail(path, out->geterror());
    write_encoded(path, memory.buffer().data(), memory.buffer().size());
    return;
  }
  const std::filesystem::path temp = core::temporary_sibling(path);
  const bool ok = out->open(temp.string(), spec) && write_pixels() && out->close();
  if (!ok) {
    const std::string why = out->geterror();
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    fail(path, why);
  }
  try {
    core::commit_temporary(temp, path);
  } catch (const core::FileWriteError& e) {
    throw ImageError(e.what());
  }
}

std::size_t checked_count(const std::filesystem::path& path, int width, int height, int channels, std::size_t held) {
  if (width <= 0 || height <= 0 || channels <= 0) fail(path, "empty image");
  const std::size_t count = static_cast<std::size_t>(width) * height * channels;
  if (held != count) fail(path, "pixel buffer holds " + std::to_string(held) + " values, expected " + std::to_string(count));
  return count;
}

}  // namespace

void write_image(const std::filesystem::path& path, int width, int height, int channels,
                 const std::vector<float>& pixels, Encoding encoding) {
  const std::size_t count = checked_count(path, width, height, channels, pixels.size());
  if (encoding == Encoding::LinearFloat) {
    write_typed(path, width, height, channels, OIIO::TypeDesc::FLOAT, pixels.data(), encoding);
    return;
  }
  const auto is_alpha = [channels](std::size_t i) {
    // Alpha (last of 2 or 4 channels) is coverage, not colour: stored without the sRGB curve.
    return (channels == 2 || channels == 4) && i % channels == static_cast<std::size_t>(channels - 1);
  };
  if (encoding == Encoding::Srgb8) {
    std::vector<std::uint8_t> bytes(count);
    for (std::size_t i = 0; i < count; ++i)
      bytes[i] = is_alpha(i) ? static_cast<std::uint8_t>(std::clamp(pixels[i], 0.0f, 1.0f) * 255.0f + 0.5f)
                             : srgb8_from_linear(pixels[i]);
    write_typed(path, width, height, channels, OIIO::TypeDesc::UINT8, bytes.data(), encoding);
    return;
  }
  std::vector<std::uint16_t> words(count);
  for (std::size_t i = 0; i < count; ++i) {
    const float v = std::clamp(pixels[i], 0.0f, 1.0f);
    words[i] = static_cast<std::uint16_t>((is_alpha(i) ? v : linear_to_srgb(v)) * 65535.0f + 0.5f);
  }
  write_typed(path, width, height, channels, OIIO::TypeDesc::UINT16, words.data(), encoding);
}

void write_code_map(const std::filesystem::path& path, int width, int height, const std::vector<std::uint16_t>& codes) {
  checked_count(path, width, height, 1, codes.size());
  write_typed(path, width, height, 1, OIIO::TypeDesc::UINT16, codes.data(), Encoding::Srgb16, {}, /*code_map=*/true);
}

void write_srgb8_image(const std::filesystem::path& path, int width, int height, int channels,
                       const std::vector<std::uint8_t>& srgb8, const Srgb8Compression& compression) {
  checked_count(path, width, height, channels, srgb8.size());
  if (compression.png_up_filter_only && path.extension() == ".png") {
    std::vector<std::uint8_t> png;
    try {
      png = encode_png8(width, height, channels, srgb8, compression.png_level);
    } catch (const std::exception& e) {
      fail(path, e.what());
    }
    write_encoded(path, png.data(), png.size());
    return;
  }
  write_typed(path, width, height, channels, OIIO::TypeDesc::UINT8, srgb8.data(), Encoding::Srgb8, compression);
}

}  // namespace utx::scene
