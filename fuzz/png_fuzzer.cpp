// A PNG as DecodePhotos reads it (scene/png_reader.h): chunks, then the pixels. Every input is
// either left to OpenImageIO, decoded, or refused with PngError.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "scene/png_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    auto png = utx::scene::PngReader::parse(std::vector<std::uint8_t>(data, data + size), "fuzz.png");
    if (!png) return 0;
    // The caller's own limits (DecodedPhoto::write) come before decode(); a fuzzed header may
    // name any size the PNG format allows, which the reader must refuse without allocating it.
    png->decode();
    volatile std::uint8_t sink = png->row(png->height() - 1)[png->row_bytes() - 1];
    (void)sink;
  } catch (const utx::scene::PngError&) {
  }
  return 0;
}
