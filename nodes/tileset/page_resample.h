#pragma once
// Atlas pages of a coarser level: the finer level's page halved in each direction (a 2 x 2 box
// filter in linear light; OpenImageIO's resize where min_side holds a page at another ratio), in
// memory, written as JPEG (glTF 2.0 core takes
// image/png and image/jpeg) or PNG. Texture coordinates stay valid, since they are relative to
// the page.

#include <cstdint>
#include <string>
#include <vector>

namespace utx::nodes::tileset {

// JPEG's chroma: at every texel (4:4:4) or at every other texel each way (4:2:0, smaller).
enum class JpegChroma { full, half };

struct PageSize {
  int width = 0, height = 0;
};

// "image/png" or "image/jpeg" from the file's signature; throws std::runtime_error for anything else.
std::string page_mime_type(const std::vector<std::uint8_t>& page);
// Throws std::runtime_error when the bytes are not a readable PNG or JPEG.
PageSize page_size(const std::vector<std::uint8_t>& page);

struct DecodedPage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> srgb8;  // width * height * 3, row-major, top row first
};

// Throws std::runtime_error when the bytes are not a readable PNG or JPEG.
DecodedPage decode_page(const std::vector<std::uint8_t>& page);
// The page at ceil(width / 2) x ceil(height / 2), each texel the mean in linear light of the 2 x 2
// it covers.
DecodedPage halved(const DecodedPage& page);
// JPEG at `jpeg_quality` (1-100) through OpenImageIO; PNG when it is 0, through the encoder of
// Bake's pages (scene/png_writer.h). Throws std::runtime_error when encoding fails.
std::vector<std::uint8_t> encode_page(const std::vector<std::uint8_t>& srgb8, int width, int height, int jpeg_quality,
                                      JpegChroma chroma = JpegChroma::half);

// The page at ceil(width / 2) x ceil(height / 2), never below `min_side` (nor above the input);
// JPEG at `jpeg_quality` (1-100), PNG when it is 0.
std::vector<std::uint8_t> halve_page(const std::vector<std::uint8_t>& page, int min_side, int jpeg_quality,
                                     JpegChroma chroma = JpegChroma::half);

}  // namespace utx::nodes::tileset
