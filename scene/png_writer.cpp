#include "scene/png_writer.h"

#include <algorithm>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#include <libdeflate.h>

namespace utx::scene {
namespace {

void put_big_endian32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void put_chunk(std::vector<std::uint8_t>& out, const char* type, const std::uint8_t* data, std::size_t bytes) {
  put_big_endian32(out, static_cast<std::uint32_t>(bytes));
  const std::size_t typed = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + bytes);
  put_big_endian32(out, static_cast<std::uint32_t>(libdeflate_crc32(0, out.data() + typed, bytes + 4)));
}

}  // namespace

std::vector<std::uint8_t> encode_png8(int width, int height, int channels, const std::vector<std::uint8_t>& pixels, int level) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4)
    throw std::invalid_argument("PNG: cannot encode " + std::to_string(width) + " x " + std::to_string(height) + " x " +
                                std::to_string(channels));
  const std::size_t row = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
  if (pixels.size() != row * static_cast<std::size_t>(height))
    throw std::invalid_argument("PNG: " + std::to_string(pixels.size()) + " bytes for " + std::to_string(width) + " x " +
                                std::to_string(height) + " x " + std::to_string(channels));

  std::vector<std::uint8_t> filtered(static_cast<std::size_t>(height) * (row + 1));
  for (std::size_t y = 0; y < static_cast<std::size_t>(height); ++y) {
    std::uint8_t* out = filtered.data() + y * (row + 1);
    const std::uint8_t* cur = pixels.data() + y * row;
    out[0] = 2;  // up
    if (y == 0) {
      std::copy(cur, cur + row, out + 1);
      continue;
    }
    const std::uint8_t* above = cur - row;
    for (std::size_t i = 0; i < row; ++i) out[1 + i] = static_cast<std::uint8_t>(cur[i] - above[i]);
  }

  const std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> deflater(
      libdeflate_alloc_compressor(std::clamp(level, 0, 12)), libdeflate_free_compressor);
  if (!deflater) throw std::bad_alloc();
  std::vector<std::uint8_t> compressed(libdeflate_zlib_compress_bound(deflater.get(), filtered.size()));
  const std::size_t compressed_bytes =
      libdeflate_zlib_compress(deflater.get(), filtered.data(), filtered.size(), compressed.data(), compressed.size());
  // 0 means the output did not fit, which the bound rules out; an empty IDAT would be a broken file.
  if (compressed_bytes == 0) throw std::runtime_error("PNG: libdeflate could not compress the image into its bound");
  compressed.resize(compressed_bytes);
  filtered = {};

  constexpr std::uint8_t kColourType[5] = {0, 0, 4, 2, 6};
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  png.reserve(compressed.size() + 128);
  std::vector<std::uint8_t> header;
  put_big_endian32(header, static_cast<std::uint32_t>(width));
  put_big_endian32(header, static_cast<std::uint32_t>(height));
  header.insert(header.end(), {8, kColourType[channels], 0, 0, 0});
  put_chunk(png, "IHDR", header.data(), header.size());
  const std::uint8_t perceptual = 0;
  put_chunk(png, "sRGB", &perceptual, 1);
  // A chunk holds at most 2^31 - 1 bytes; pages are far smaller, but nothing here assumes it.
  constexpr std::size_t kChunkBytes = std::size_t{1} << 30;
  for (std::size_t at = 0; at < compressed.size(); at += kChunkBytes)
    put_chunk(png, "IDAT", compressed.data() + at, std::min(kChunkBytes, compressed.size() - at));
  put_chunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace utx::scene
