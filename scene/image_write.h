#pragma once
// Writing images: photos and atlas pages (8/16-bit, sRGB-encoded) and float maps (EXR, linear).
// Every write is atomic: a temporary file in the same folder, then a rename.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace utx::scene {

enum class Encoding {
  Srgb8,     // linear input encoded with the sRGB curve into 8 bits (PNG, JPEG, TIFF)
  Srgb16,    // same, 16 bits (PNG, TIFF)
  LinearFloat,  // 32-bit float, no conversion (EXR, TIFF)
};

// `pixels` holds width*height*channels floats, row-major, top row first. The format follows the
// extension: JPEG at quality 95, PNG at zlib level 3, EXR uncompressed in 64x64 tiles. Throws
// ImageError naming the file on failure; no partial file remains.
void write_image(const std::filesystem::path& path, int width, int height, int channels,
                 const std::vector<float>& pixels, Encoding encoding);

// A one-channel map of 16-bit codes stored as given, no curve (depth maps: nodes/common/depth_codes.h):
// TIFF in 64x64 tiles, each deflated after the horizontal predictor, so a window reads only the
// tiles it covers. Read back through ImageStore::read_channel as code / 65535. Throws ImageError
// naming the file on failure; no partial file remains.
void write_code_map(const std::filesystem::path& path, int width, int height, const std::vector<std::uint16_t>& codes);

// The 8-bit sRGB code of a linear value in [0, 1] (clamped), exactly as `write_image` encodes it,
// so large images can be held already encoded (one byte per channel instead of four).
std::uint8_t srgb8_from_linear(float linear);

// How 8-bit images are compressed, for writers that trade file size for encoding time.
struct Srgb8Compression {
  int jpeg_quality = 95;           // 1-100
  int png_level = 3;               // zlib level 0-9
  // One PNG filter (each row minus the one above) instead of libpng's adaptive choice, and the
  // project's encoder (scene/png_writer.h, libdeflate at png_level) instead of libpng and zlib.
  bool png_up_filter_only = false;
};

// `srgb8` holds width*height*channels sRGB-encoded bytes (alpha, if any, stored as is).
void write_srgb8_image(const std::filesystem::path& path, int width, int height, int channels,
                       const std::vector<std::uint8_t>& srgb8, const Srgb8Compression& compression = {});

}  // namespace utx::scene
