#include "scene/png_reader.h"

#include <bit>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <libdeflate.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace utx::scene {
namespace {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
// The PNG limit on a side; the caller applies its own, smaller ones before decode().
constexpr std::uint32_t kPngMaxSide = 0x7fffffffu;
constexpr double kMaxDeflateRatio = 1032.0;

std::uint32_t big_endian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

bool is_chunk(const std::uint8_t* type, const char* name) { return std::memcmp(type, name, 4) == 0; }

[[noreturn]] void fail_png(const std::filesystem::path& file, const std::string& why) {
  throw PngError("PNG '" + file.string() + "': " + why);
}

bool has_signature(const std::uint8_t* bytes, std::size_t size) {
  return size >= sizeof kSignature && std::memcmp(bytes, kSignature, sizeof kSignature) == 0;
}

// The whole file when it starts as a PNG does; nothing else of it is read otherwise (DecodePhotos
// asks about every photo, JPEGs included).
std::optional<std::vector<std::uint8_t>> read_if_png(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_png(file, std::string("cannot open (") + std::strerror(errno) + ")");
  std::uint8_t start[sizeof kSignature] = {};
  in.read(reinterpret_cast<char*>(start), sizeof start);
  if (!has_signature(start, static_cast<std::size_t>(in.gcount()))) return std::nullopt;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) fail_png(file, "cannot tell its size");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) fail_png(file, "cannot read");
  return bytes;
}

int paeth_predictor(int left, int up, int up_left) {
  const int estimate = left + up - up_left;
  const int to_left = std::abs(estimate - left), to_up = std::abs(estimate - up), to_up_left = std::abs(estimate - up_left);
  if (to_left <= to_up && to_left <= to_up_left) return left;
  return to_up <= to_up_left ? up : up_left;
}

#if defined(__SSE2__)
// Pixels of 3 or 4 bytes widened to 16-bit lanes, one pixel at a time: each pixel depends on the
// one to its left, so the lanes are the pixel's channels. Loads and stores move 4 bytes but at the
// last pixel, where they move the pixel's own; each size is a constant, so a move is one
// instruction. A 3-byte pixel's fourth byte is the next pixel's, still filtered: its lane carries
// it through unchanged (its left, up and up-left lanes are kept at zero, so its prediction is 0).
template <int kMoved>
__m128i load_pixel(const std::uint8_t* p) {
  std::uint32_t v = 0;
  std::memcpy(&v, p, kMoved);
  return _mm_unpacklo_epi8(_mm_cvtsi32_si128(static_cast<int>(v)), _mm_setzero_si128());
}
template <int kMoved>
void store_pixel(std::uint8_t* p, __m128i lanes) {
  const auto v = static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_packus_epi16(lanes, lanes)));
  std::memcpy(p, &v, kMoved);
}
__m128i absolute(__m128i x) { return _mm_max_epi16(x, _mm_sub_epi16(_mm_setzero_si128(), x)); }
__m128i select(__m128i mask, __m128i if_set, __m128i if_clear) {
  return _mm_or_si128(_mm_and_si128(mask, if_set), _mm_andnot_si128(mask, if_clear));
}
// The low byte of the pixel's own lanes; the low byte of all four.
template <int kBytes>
__m128i pixel_lanes() {
  return kBytes == 3 ? _mm_set_epi16(0, 0, 0, 0, 0, 0xff, 0xff, 0xff) : _mm_set_epi16(0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff);
}
__m128i stored_lanes() { return _mm_set_epi16(0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff); }

// Calls step(i, moved) for each pixel, `moved` being 4 but for the last pixel.
template <int kBytes, typename Step>
void for_each_pixel(std::size_t bytes, Step&& step) {
  if (bytes == 0) return;
  std::size_t i = 0;
  for (; i + kBytes < bytes; i += kBytes) step(i, std::integral_constant<int, 4>{});
  step(i, std::integral_constant<int, kBytes>{});
}

template <int kBytes>
void unfilter_paeth_sse2(std::uint8_t* row, const std::uint8_t* above, std::size_t bytes) {
  const __m128i own = pixel_lanes<kBytes>(), all = stored_lanes();
  __m128i left = _mm_setzero_si128(), up_left = left;
  for_each_pixel<kBytes>(bytes, [&](std::size_t i, auto moved) {
    constexpr int kMoved = decltype(moved)::value;
    const __m128i up = _mm_and_si128(load_pixel<kMoved>(above + i), own), stored = load_pixel<kMoved>(row + i);
    const __m128i up_minus = _mm_sub_epi16(up, up_left), left_minus = _mm_sub_epi16(left, up_left);
    const __m128i to_left = absolute(up_minus), to_up = absolute(left_minus),
                  to_up_left = absolute(_mm_add_epi16(up_minus, left_minus));
    const __m128i nearest = _mm_min_epi16(to_up_left, _mm_min_epi16(to_left, to_up));
    const __m128i prediction = select(_mm_cmpeq_epi16(to_left, nearest), left,
                                      select(_mm_cmpeq_epi16(to_up, nearest), up, up_left));
    const __m128i sum = _mm_add_epi16(stored, prediction);
    store_pixel<kMoved>(row + i, _mm_and_si128(sum, all));
    left = _mm_and_si128(sum, own);
    up_left = up;
  });
}

template <int kBytes>
void unfilter_average_sse2(std::uint8_t* row, const std::uint8_t* above, std::size_t bytes) {
  const __m128i own = pixel_lanes<kBytes>(), all = stored_lanes();
  __m128i left = _mm_setzero_si128();
  for_each_pixel<kBytes>(bytes, [&](std::size_t i, auto moved) {
    constexpr int kMoved = decltype(moved)::value;
    const __m128i up = _mm_and_si128(load_pixel<kMoved>(above + i), own), stored = load_pixel<kMoved>(row + i);
    const __m128i sum = _mm_add_epi16(stored, _mm_srli_epi16(_mm_add_epi16(left, up), 1));
    store_pixel<kMoved>(row + i, _mm_and_si128(sum, all));
    left = _mm_and_si128(sum, own);
  });
}
#endif

}  // namespace

bool unfilter_row_portable(int filter, std::uint8_t* row, const std::uint8_t* above, std::size_t bytes, int pixel_bytes) {
  const auto n = static_cast<std::size_t>(pixel_bytes);
  for (std::size_t i = 0; i < bytes; ++i) {
    const int left = i >= n ? row[i - n] : 0, up = above[i], up_left = i >= n ? above[i - n] : 0;
    int prediction = 0;
    switch (filter) {
      case 0: prediction = 0; break;
      case 1: prediction = left; break;
      case 2: prediction = up; break;
      case 3: prediction = (left + up) / 2; break;
      case 4: prediction = paeth_predictor(left, up, up_left); break;
      default: return false;
    }
    row[i] = static_cast<std::uint8_t>(row[i] + prediction);
  }
  return true;
}

bool unfilter_row(int filter, std::uint8_t* row, const std::uint8_t* above, std::size_t bytes, int pixel_bytes) {
  switch (filter) {
    case 0: return true;
    case 2:
      for (std::size_t i = 0; i < bytes; ++i) row[i] = static_cast<std::uint8_t>(row[i] + above[i]);
      return true;
#if defined(__SSE2__)
    case 3:
    case 4:
      if (pixel_bytes != 3 && pixel_bytes != 4) break;
      if (filter == 3) pixel_bytes == 3 ? unfilter_average_sse2<3>(row, above, bytes) : unfilter_average_sse2<4>(row, above, bytes);
      else pixel_bytes == 3 ? unfilter_paeth_sse2<3>(row, above, bytes) : unfilter_paeth_sse2<4>(row, above, bytes);
      return true;
#endif
    default: break;
  }
  return unfilter_row_portable(filter, row, above, bytes, pixel_bytes);
}

std::optional<PngReader> PngReader::open(const std::filesystem::path& file) {
  std::optional<std::vector<std::uint8_t>> bytes = read_if_png(file);
  if (!bytes) return std::nullopt;
  return parse(std::move(*bytes), file);
}

std::optional<PngReader> PngReader::parse(std::vector<std::uint8_t> bytes, const std::filesystem::path& file) {
  if (!has_signature(bytes.data(), bytes.size())) return std::nullopt;
  PngReader reader;
  reader.file_ = file;
  bool have_header = false, have_end = false, data_ended = false;
  // The IDAT chunks' data is moved to the front of the file's bytes as it is met (always to before
  // the chunk being read), so the joined data needs no second buffer.
  std::size_t joined = 0;
  std::size_t at = sizeof kSignature;
  while (!have_end) {
    if (bytes.size() - at < 12) fail_png(file, "ends inside a chunk header at byte " + std::to_string(at));
    const std::uint32_t length = big_endian32(bytes.data() + at);
    if (length > bytes.size() - at - 12)
      fail_png(file, "chunk at byte " + std::to_string(at) + " is " + std::to_string(length) + " bytes long, past the end of the file");
    std::uint8_t type[4];  // kept aside: moving the image data forward may overwrite the chunk's header
    std::memcpy(type, bytes.data() + at + 4, 4);
    const std::uint8_t* data = bytes.data() + at + 8;
    const bool critical = (type[0] & 0x20) == 0;
    if (critical) {
      const auto crc = static_cast<std::uint32_t>(libdeflate_crc32(0, bytes.data() + at + 4, length + 4));
      if (crc != big_endian32(data + length))
        fail_png(file, "chunk '" + std::string(reinterpret_cast<const char*>(type), 4) + "' at byte " + std::to_string(at) +
                       " has a wrong checksum");
    }
    if (!have_header && !is_chunk(type, "IHDR")) fail_png(file, "does not start with its IHDR chunk");
    if (is_chunk(type, "IHDR")) {
      if (have_header || length != 13) fail_png(file, "has a damaged IHDR chunk");
      have_header = true;
      const std::uint32_t width = big_endian32(data), height = big_endian32(data + 4);
      const int depth = data[8], colour = data[9], compression = data[10], filtering = data[11], interlace = data[12];
      if (width == 0 || height == 0 || width > kPngMaxSide || height > kPngMaxSide)
        fail_png(file, "has a size of " + std::to_string(width) + " x " + std::to_string(height));
      if (compression != 0 || filtering != 0) fail_png(file, "names an unknown compression or filter method");
      const int channels = colour == 0 ? 1 : colour == 2 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 0;
      if (channels == 0 || (depth != 8 && depth != 16) || interlace != 0) return std::nullopt;  // palette, low depths, Adam7
      reader.width_ = static_cast<int>(width);
      reader.height_ = static_cast<int>(height);
      reader.channels_ = channels;
      reader.sample_bytes_ = depth / 8;
    } else if (is_chunk(type, "IDAT")) {
      if (data_ended) fail_png(file, "has an IDAT chunk at byte " + std::to_string(at) + " after other chunks that ended the image data");
      std::memmove(bytes.data() + joined, data, length);
      joined += length;
    } else if (is_chunk(type, "IEND")) {
      have_end = true;
    } else if (is_chunk(type, "tRNS") || critical) {
      return std::nullopt;  // a transparent colour becomes an alpha channel in libpng; other critical chunks are unknown here
    }
    if (joined > 0 && !is_chunk(type, "IDAT")) data_ended = true;
    at += 12 + static_cast<std::size_t>(length);
  }
  if (joined == 0) fail_png(file, "has no image data (IDAT chunk)");
  bytes.resize(joined);
  reader.compressed_ = std::move(bytes);
  return reader;
}

void PngReader::decode() {
  const std::size_t row = row_bytes();
  const auto height = static_cast<std::size_t>(height_);
  // Deflate cannot expand its input more than 1032 times (a 258-byte match per 2 bits, at most).
  if (static_cast<double>(height) * static_cast<double>(row + 1) > kMaxDeflateRatio * static_cast<double>(compressed_.size()) + 1024.0)
    fail_png(file_, "image data is shorter than its size says (" + std::to_string(compressed_.size()) +
                        " compressed bytes for " + std::to_string(width_) + " x " + std::to_string(height_) + " pixels)");
  image_.resize(height * (row + 1));
  const std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)> inflater(
      libdeflate_alloc_decompressor(), libdeflate_free_decompressor);
  if (!inflater) fail_png(file_, "no memory for its decompressor");
  // Without a count of the bytes written, anything but exactly the image's size is an error.
  switch (libdeflate_zlib_decompress(inflater.get(), compressed_.data(), compressed_.size(), image_.data(),
                                     image_.size(), nullptr)) {
    case LIBDEFLATE_SUCCESS: break;
    case LIBDEFLATE_SHORT_OUTPUT: fail_png(file_, "image data is shorter than its size says");
    case LIBDEFLATE_INSUFFICIENT_SPACE: fail_png(file_, "image data is longer than its size says");
    default: fail_png(file_, "image data is damaged (not a valid zlib stream, or a wrong checksum)");
  }
  compressed_ = {};
  const std::vector<std::uint8_t> zeros(row, 0);
  const int pixel_bytes = channels_ * sample_bytes_;
  for (std::size_t y = 0; y < height; ++y) {
    std::uint8_t* stored = image_.data() + y * (row + 1);
    const std::uint8_t* above = y > 0 ? stored - row : zeros.data();
    if (!unfilter_row(stored[0], stored + 1, above, row, pixel_bytes))
      fail_png(file_, "row " + std::to_string(y) + " names filter " + std::to_string(stored[0]) + ", which PNG does not define");
  }
  if (sample_bytes_ == 2 && std::endian::native == std::endian::little)  // PNG stores them most significant byte first
    for (int y = 0; y < height_; ++y) {
      std::uint8_t* samples = image_.data() + static_cast<std::size_t>(y) * (row + 1) + 1;
      for (std::size_t i = 0; i + 1 < row; i += 2) std::swap(samples[i], samples[i + 1]);
    }
}

}  // namespace utx::scene
