// The PNG reader DecodePhotos uses (scene/png_reader.h): the samples OpenImageIO gives for every
// kind of PNG it takes, each of PNG's five row filters undone, the PNGs it does not take left to
// OpenImageIO, and damage reported with the file and what is wrong. Then the encoder of Bake's
// pages (scene/png_writer.h): what it writes, OpenImageIO and the reader read back exactly.

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <libdeflate.h>
#include <OpenImageIO/imageio.h>

#include "scene/decoded_photo.h"
#include "scene/image_write.h"
#include "scene/png_reader.h"
#include "scene/png_writer.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

using testing::TempDir;

std::vector<std::uint8_t> random_bytes(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> bytes(n);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  return bytes;
}

// Samples that change smoothly with noise on top, as in a photo: the adaptive filter of libpng
// then picks different filters on different rows.
template <typename Sample>
std::vector<Sample> photo_like(int w, int h, int channels, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const int top = sizeof(Sample) == 1 ? 255 : 65535;
  std::vector<Sample> samples(static_cast<std::size_t>(w) * h * channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        const int smooth = (x * 5 + y * 3 + c * 40) * top / 600;
        const int noise = static_cast<int>(rng() % 9) - 4;
        samples[(static_cast<std::size_t>(y) * w + x) * channels + c] = static_cast<Sample>(std::clamp(smooth + noise, 0, top));
      }
  return samples;
}

std::vector<std::uint8_t> decode_with_openimageio(const std::filesystem::path& file) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(file.string(), &config);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<std::uint8_t> pixels(spec.image_bytes(true));
  EXPECT_TRUE(in->read_native_scanlines(0, 0, 0, spec.height, 0, pixels.data())) << in->geterror();
  return pixels;
}

std::vector<std::uint8_t> decode_with_reader(const std::filesystem::path& file) {
  auto png = PngReader::open(file);
  EXPECT_TRUE(png.has_value()) << file << " was left to OpenImageIO";
  if (!png) return {};
  png->decode();
  std::vector<std::uint8_t> pixels;
  for (int y = 0; y < png->height(); ++y) pixels.insert(pixels.end(), png->row(y), png->row(y) + png->row_bytes());
  return pixels;
}

// A PNG written here, chunk by chunk, so that each row's filter and every header field is chosen
// by the test.
struct HandMadePng {
  int width = 0, height = 0, channels = 3, depth = 8, colour_type = 2, interlace = 0;
  std::vector<std::uint8_t> pixels;  // rows of samples, 16-bit ones most significant byte first
  std::vector<int> row_filters;      // filter of row y: row_filters[y % size]
  bool transparent_colour = false;   // adds a tRNS chunk
  std::vector<std::uint8_t> stored_rows;  // when set, the image data as stored, instead of filtering `pixels`
  bool text_between_data_chunks = false;  // what PNG forbids: the IDAT chunks must follow each other

  std::size_t row_bytes() const { return static_cast<std::size_t>(width) * channels * depth / 8; }

  std::vector<std::uint8_t> filtered_rows() const {
    const std::size_t row = row_bytes(), pixel = static_cast<std::size_t>(channels) * depth / 8;
    std::vector<std::uint8_t> out;
    const std::vector<std::uint8_t> zeros(row, 0);
    for (int y = 0; y < height; ++y) {
      const std::uint8_t* cur = pixels.data() + static_cast<std::size_t>(y) * row;
      const std::uint8_t* up = y > 0 ? cur - row : zeros.data();
      const int filter = row_filters[static_cast<std::size_t>(y) % row_filters.size()];
      out.push_back(static_cast<std::uint8_t>(filter));
      for (std::size_t i = 0; i < row; ++i) {
        const int a = i >= pixel ? cur[i - pixel] : 0, b = up[i], c = i >= pixel ? up[i - pixel] : 0;
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        const int paeth = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
        const int prediction = filter == 1 ? a : filter == 2 ? b : filter == 3 ? (a + b) / 2 : filter == 4 ? paeth : 0;
        out.push_back(static_cast<std::uint8_t>(cur[i] - prediction));
      }
    }
    return out;
  }

  static void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
  }
  static void chunk(std::vector<std::uint8_t>& out, const char* type, const std::vector<std::uint8_t>& data) {
    put32(out, static_cast<std::uint32_t>(data.size()));
    std::vector<std::uint8_t> typed(type, type + 4);
    typed.insert(typed.end(), data.begin(), data.end());
    out.insert(out.end(), typed.begin(), typed.end());
    put32(out, static_cast<std::uint32_t>(libdeflate_crc32(0, typed.data(), typed.size())));
  }

  std::vector<std::uint8_t> file_bytes() const {
    std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::vector<std::uint8_t> header;
    put32(header, static_cast<std::uint32_t>(width));
    put32(header, static_cast<std::uint32_t>(height));
    header.insert(header.end(), {static_cast<std::uint8_t>(depth), static_cast<std::uint8_t>(colour_type), 0, 0,
                                 static_cast<std::uint8_t>(interlace)});
    chunk(out, "IHDR", header);
    if (transparent_colour) chunk(out, "tRNS", {0, 0, 0, 0, 0, 0});
    const std::vector<std::uint8_t> raw = stored_rows.empty() ? filtered_rows() : stored_rows;
    libdeflate_compressor* deflater = libdeflate_alloc_compressor(6);
    std::vector<std::uint8_t> compressed(libdeflate_zlib_compress_bound(deflater, raw.size()));
    compressed.resize(libdeflate_zlib_compress(deflater, raw.data(), raw.size(), compressed.data(), compressed.size()));
    libdeflate_free_compressor(deflater);
    // Two IDAT chunks, so that joining them is part of what is read.
    const std::size_t half = compressed.size() / 2;
    chunk(out, "tEXt", {'K', 0, 'v'});
    chunk(out, "IDAT", {compressed.begin(), compressed.begin() + static_cast<std::ptrdiff_t>(half)});
    if (text_between_data_chunks) chunk(out, "tEXt", {'K', 0, 'w'});
    chunk(out, "IDAT", {compressed.begin() + static_cast<std::ptrdiff_t>(half), compressed.end()});
    chunk(out, "IEND", {});
    return out;
  }

  void write(const std::filesystem::path& file) const {
    const auto bytes = file_bytes();
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
};

HandMadePng rgb_with_every_filter(int width, int height) {
  HandMadePng png;
  png.width = width;
  png.height = height;
  png.pixels = random_bytes(png.row_bytes() * height, 7);
  png.row_filters = {0, 1, 2, 3, 4, 4, 3, 2, 1};
  return png;
}

std::string error_of_decoding(const std::filesystem::path& file) {
  try {
    auto png = PngReader::open(file);
    if (!png) return "left to OpenImageIO";
    png->decode();
  } catch (const PngError& e) {
    return e.what();
  }
  return "no error";
}

TEST(UnfilterRow, VectorisedRowsEqualThePortableOnesForEveryFilterAndPixelSize) {
  for (int pixel_bytes = 1; pixel_bytes <= 8; ++pixel_bytes)
    for (int pixels : {1, 2, 3, 5, 16, 33}) {
      const std::size_t bytes = static_cast<std::size_t>(pixels) * pixel_bytes;
      const auto filtered = random_bytes(bytes, static_cast<std::uint32_t>(pixel_bytes * 100 + pixels));
      const auto above = random_bytes(bytes, static_cast<std::uint32_t>(pixel_bytes * 100 + pixels + 50));
      for (int filter = 0; filter <= 4; ++filter) {
        // The row between two guard bytes: a store beyond it shows.
        std::vector<std::uint8_t> fast(bytes + 2, 0xab);
        std::copy(filtered.begin(), filtered.end(), fast.begin() + 1);
        std::vector<std::uint8_t> portable = fast;
        ASSERT_TRUE(unfilter_row(filter, fast.data() + 1, above.data(), bytes, pixel_bytes));
        ASSERT_TRUE(unfilter_row_portable(filter, portable.data() + 1, above.data(), bytes, pixel_bytes));
        EXPECT_EQ(fast, portable) << "filter " << filter << ", " << pixel_bytes << "-byte pixels, " << pixels << " pixels";
      }
    }
  std::vector<std::uint8_t> row(12), above(12);
  EXPECT_FALSE(unfilter_row(5, row.data(), above.data(), 12, 3));
}

TEST(PngReader, UndoesEachRowFilterTheFileNames) {
  TempDir dir;
  for (int width : {1, 2, 37}) {
    const HandMadePng png = rgb_with_every_filter(width, 23);
    png.write(dir / "f.png");
    EXPECT_EQ(decode_with_reader(dir / "f.png"), png.pixels) << "width " << width;
    EXPECT_EQ(decode_with_openimageio(dir / "f.png"), png.pixels) << "width " << width << ": the test's PNG itself";
  }
}

TEST(PngReader, GivesTheSamplesOpenImageIoGivesForEveryKindItTakes) {
  TempDir dir;
  for (int channels = 1; channels <= 4; ++channels)
    for (const OIIO::TypeDesc format : {OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT16}) {
      const std::filesystem::path file = dir / ("c" + std::to_string(channels) + "_" + format.c_str() + ".png");
      const int w = 61, h = 29;
      OIIO::ImageSpec spec(w, h, channels, format);
      if (channels == 2 || channels == 4) spec.alpha_channel = channels - 1;
      spec.attribute("oiio:UnassociatedAlpha", 1);
      auto out = OIIO::ImageOutput::create(file.string());
      ASSERT_TRUE(out && out->open(file.string(), spec)) << OIIO::geterror();
      const auto seed = static_cast<std::uint32_t>(channels * 10 + format.size());
      if (format == OIIO::TypeDesc::UINT8) {
        const auto samples = photo_like<std::uint8_t>(w, h, channels, seed);
        ASSERT_TRUE(out->write_image(format, samples.data()));
      } else {
        const auto samples = photo_like<std::uint16_t>(w, h, channels, seed);
        ASSERT_TRUE(out->write_image(format, samples.data()));
      }
      ASSERT_TRUE(out->close());
      const auto expected = decode_with_openimageio(file);
      ASSERT_EQ(expected.size(), static_cast<std::size_t>(w) * h * channels * format.size());
      EXPECT_EQ(decode_with_reader(file), expected) << file.filename();
    }
}

TEST(PngReader, LeavesPalettesTransparentColoursAndInterlacingToOpenImageIo) {
  TempDir dir;
  HandMadePng png = rgb_with_every_filter(8, 8);
  png.transparent_colour = true;
  png.write(dir / "trns.png");
  EXPECT_FALSE(PngReader::open(dir / "trns.png").has_value());

  HandMadePng palette = rgb_with_every_filter(8, 8);
  palette.colour_type = 3;
  palette.channels = 1;
  palette.pixels.assign(64, 0);
  palette.write(dir / "palette.png");
  EXPECT_FALSE(PngReader::open(dir / "palette.png").has_value());

  HandMadePng interlaced = rgb_with_every_filter(8, 8);
  interlaced.interlace = 1;
  interlaced.write(dir / "adam7.png");
  EXPECT_FALSE(PngReader::open(dir / "adam7.png").has_value());

  std::ofstream(dir / "photo.jpg", std::ios::binary) << "\xff\xd8\xff\xe0 not a png";
  EXPECT_FALSE(PngReader::open(dir / "photo.jpg").has_value());
}

TEST(PngReader, DamageIsAnErrorNamingTheFileAndWhatIsWrong) {
  TempDir dir;
  const HandMadePng png = rgb_with_every_filter(40, 30);
  const std::vector<std::uint8_t> good = png.file_bytes();
  const auto write = [&](const std::string& name, const std::vector<std::uint8_t>& bytes) {
    std::ofstream(dir / name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    return dir / name;
  };
  constexpr std::size_t kFirstIdatData = 8 + 25 + 8;  // signature, IHDR chunk, IDAT length and type

  std::vector<std::uint8_t> flipped = good;
  flipped[kFirstIdatData + 20] ^= 0x10;
  const std::string checksum = error_of_decoding(write("flipped.png", flipped));
  EXPECT_NE(checksum.find("flipped.png"), std::string::npos) << checksum;
  EXPECT_NE(checksum.find("'IDAT'"), std::string::npos) << checksum;
  EXPECT_NE(checksum.find("wrong checksum"), std::string::npos) << checksum;

  const std::vector<std::uint8_t> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(good.size() / 2));
  const std::string truncated = error_of_decoding(write("cut.png", cut));
  EXPECT_NE(truncated.find("cut.png"), std::string::npos) << truncated;
  EXPECT_NE(truncated.find("past the end of the file"), std::string::npos) << truncated;

  HandMadePng wrong_filter = png;
  wrong_filter.stored_rows = png.filtered_rows();
  wrong_filter.stored_rows[5 * (png.row_bytes() + 1)] = 7;  // row 5 names filter 7; the chunks stay consistent
  const std::string filter = error_of_decoding(write("filter.png", wrong_filter.file_bytes()));
  EXPECT_NE(filter.find("filter.png"), std::string::npos) << filter;
  EXPECT_NE(filter.find("row 5 names filter 7"), std::string::npos) << filter;

  HandMadePng taller = png;
  taller.stored_rows = png.filtered_rows();
  taller.height = 31;  // the header promises a row the image data does not hold
  const std::string shorter = error_of_decoding(write("short.png", taller.file_bytes()));
  EXPECT_NE(shorter.find("short.png"), std::string::npos) << shorter;
  EXPECT_NE(shorter.find("shorter than its size says"), std::string::npos) << shorter;

  HandMadePng huge = png;
  huge.stored_rows = png.filtered_rows();
  huge.width = huge.height = 100000;  // 30 GB of pixels from 4 KB of data: refused, not allocated
  const std::string too_large = error_of_decoding(write("huge.png", huge.file_bytes()));
  EXPECT_NE(too_large.find("huge.png"), std::string::npos) << too_large;
  EXPECT_NE(too_large.find("shorter than its size says"), std::string::npos) << too_large;

  HandMadePng split = png;
  split.text_between_data_chunks = true;
  const std::string apart = error_of_decoding(write("split.png", split.file_bytes()));
  EXPECT_NE(apart.find("split.png"), std::string::npos) << apart;
  EXPECT_NE(apart.find("after other chunks that ended the image data"), std::string::npos) << apart;
}

TEST(PngReader, DamagedPngLeavesNoDecodedCopy) {
  TempDir dir;
  const HandMadePng png = rgb_with_every_filter(40, 30);
  std::vector<std::uint8_t> bytes = png.file_bytes();
  bytes[8 + 25 + 8 + 20] ^= 0x10;
  std::ofstream(dir / "p.png", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  try {
    DecodedPhoto::write(dir / "p.png", dir / "p.rows", 16, 0);
    FAIL() << "no error";
  } catch (const DecodedPhotoError& e) {
    EXPECT_NE(std::string(e.what()).find("p.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "p.rows"));
}

TEST(PngWriter, PagesReadBackExactlyThroughOpenImageIoAndTheReader) {
  TempDir dir;
  for (int channels = 1; channels <= 4; ++channels)
    for (int level : {0, 1, 6}) {
      const int w = 45, h = 17;
      const auto pixels = photo_like<std::uint8_t>(w, h, channels, static_cast<std::uint32_t>(channels + 10 * level));
      const std::filesystem::path file = dir / ("page" + std::to_string(channels) + "_" + std::to_string(level) + ".png");
      Srgb8Compression compression;
      compression.png_level = level;
      compression.png_up_filter_only = true;
      write_srgb8_image(file, w, h, channels, pixels, compression);
      EXPECT_EQ(decode_with_openimageio(file), pixels) << file.filename();
      EXPECT_EQ(decode_with_reader(file), pixels) << file.filename();
    }
  const auto noise = random_bytes(300 * 200 * 3, 3);
  EXPECT_GT(encode_png8(300, 200, 3, noise, 1).size(), noise.size()) << "noise does not compress";
  EXPECT_LT(encode_png8(300, 200, 3, std::vector<std::uint8_t>(noise.size(), 90), 1).size(), 2000u) << "a flat page does";
  EXPECT_THROW((void)encode_png8(300, 200, 5, noise, 1), std::invalid_argument);  // no 5-channel PNG
  EXPECT_THROW((void)encode_png8(300, 199, 3, noise, 1), std::invalid_argument);
}

}  // namespace
}  // namespace utx::scene
