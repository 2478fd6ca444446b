// JPEG rows decoded straight from the file (scene/jpeg_rows.h), through JpegRows and through the
// image store: every window, in any order, holds exactly the samples a full decode by
// OpenImageIO gives, for the layouts cameras write (4:2:0, 4:2:2, 4:4:4, grey, restart markers,
// odd sizes); a progressive JPEG is left to OpenImageIO; a truncated one fails naming the file.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <jpeglib.h>
#include <OpenImageIO/imageio.h>

#include "scene/image_store.h"
#include "scene/jpeg_rows.h"
#include "tests/scene/coded_photo.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

using testing::TempDir;

struct JpegLayout {
  std::string name;
  int width = 0, height = 0, components = 3;
  int h_sampling = 2, v_sampling = 2;  // of the luma: 2x2 is 4:2:0, 2x1 4:2:2, 1x1 4:4:4
  int restart_rows = 0;               // a restart marker every this many MCU rows; 0: none
  bool progressive = false;
};

// Photo-like content: smooth gradients with texture, so every DCT coefficient band is used.
std::uint8_t sample_at(int x, int y, int c) {
  const double v = 128 + 60 * std::sin(0.031 * x + 0.017 * y + c) + 40 * std::sin(0.37 * x * (c + 1)) * std::cos(0.29 * y);
  return static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
}

// Written with libjpeg itself: OpenImageIO's writer sets neither restart markers nor every layout.
void write_jpeg(const std::filesystem::path& path, const JpegLayout& l) {
  jpeg_compress_struct info{};
  jpeg_error_mgr err{};
  info.err = jpeg_std_error(&err);
  jpeg_create_compress(&info);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  jpeg_stdio_dest(&info, file);
  info.image_width = static_cast<JDIMENSION>(l.width);
  info.image_height = static_cast<JDIMENSION>(l.height);
  info.input_components = l.components;
  info.in_color_space = l.components == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, 90, TRUE);
  if (l.components == 3) {
    info.comp_info[0].h_samp_factor = l.h_sampling;
    info.comp_info[0].v_samp_factor = l.v_sampling;
  }
  info.restart_in_rows = l.restart_rows;
  if (l.progressive) jpeg_simple_progression(&info);
  jpeg_start_compress(&info, TRUE);
  std::vector<std::uint8_t> row(static_cast<std::size_t>(l.width) * l.components);
  for (int y = 0; y < l.height; ++y) {
    for (int x = 0; x < l.width; ++x)
      for (int c = 0; c < l.components; ++c) row[static_cast<std::size_t>(x) * l.components + c] = sample_at(x, y, c);
    JSAMPROW rows[1] = {row.data()};
    jpeg_write_scanlines(&info, rows, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  std::fclose(file);
}

// The whole photo as OpenImageIO decodes it from the top: what the store gave before.
std::vector<std::uint8_t> full_decode(const std::filesystem::path& path) {
  auto input = OIIO::ImageInput::open(path.string());
  EXPECT_TRUE(input) << OIIO::geterror();
  if (!input) return {};
  const OIIO::ImageSpec& s = input->spec();
  std::vector<std::uint8_t> all(static_cast<std::size_t>(s.width) * s.height * s.nchannels);
  EXPECT_TRUE(input->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::UINT8, all.data()));
  return all;
}

const std::vector<JpegLayout> kLayouts = {
    {"420_odd", 1601, 1199, 3, 2, 2, 0, false},
    {"422", 640, 333, 3, 2, 1, 0, false},
    {"444", 517, 290, 3, 1, 1, 0, false},
    {"grey", 301, 211, 1, 1, 1, 0, false},
    {"420_restart_every_row", 700, 410, 3, 2, 2, 1, false},
    {"420_restart_every_5_rows", 700, 410, 3, 2, 2, 5, false},
    {"tiny", 17, 9, 3, 2, 2, 0, false},
};

class JpegRowsLayouts : public ::testing::TestWithParam<JpegLayout> {};

TEST_P(JpegRowsLayouts, RowsInAnyOrderAreThoseOfAFullDecode) {
  const JpegLayout& l = GetParam();
  TempDir dir;
  const auto path = dir / (l.name + ".jpg");
  write_jpeg(path, l);
  const std::vector<std::uint8_t> expected = full_decode(path);
  auto rows = JpegRows::open(path);
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->width(), l.width);
  ASSERT_EQ(rows->height(), l.height);
  ASSERT_EQ(rows->channels(), l.components);
  const std::size_t row = rows->row_bytes();
  // Forward with gaps, backward (a restart), rows off the iMCU grid, the last row, one row.
  std::vector<std::pair<int, int>> ranges = {{l.height / 2, std::min(l.height, l.height / 2 + 7)}, {l.height - 3, l.height},
                                             {0, 1},
                                             {3, std::min(l.height, 40)},
                                             {std::min(l.height - 1, 41), std::min(l.height, 64)},
                                             {l.height - 1, l.height}};
  std::mt19937 random(7);
  for (int k = 0; k < 10; ++k) {
    const int y0 = static_cast<int>(random() % static_cast<unsigned>(l.height));
    ranges.push_back({y0, std::min(l.height, y0 + 1 + static_cast<int>(random() % 50))});
  }
  for (const auto& [y0, y1] : ranges) {
    std::vector<std::uint8_t> got(row * (y1 - y0));
    rows->read(y0, y1, got.data());
    const std::vector<std::uint8_t> want(expected.begin() + static_cast<std::ptrdiff_t>(row * y0),
                                         expected.begin() + static_cast<std::ptrdiff_t>(row * y1));
    EXPECT_EQ(got, want) << l.name << " rows " << y0 << ".." << y1;
  }
}

TEST_P(JpegRowsLayouts, StoreWindowsAreThoseOfAFullDecode) {
  const JpegLayout& l = GetParam();
  TempDir dir;
  const auto path = dir / (l.name + ".jpg");
  write_jpeg(path, l);
  const std::vector<std::uint8_t> expected = full_decode(path);
  ImageStore::Options options;
  options.cache_mib = 1;  // strips are evicted and decoded again, out of order
  options.strip_rows = 24;
  ImageStore store(options);
  const std::vector<PixelRect> windows = {{l.width / 3, l.height - 20, l.width, l.height},
                                          {0, 0, l.width, l.height},
                                          {5, l.height / 2, l.width / 2, l.height / 2 + 30},
                                          {0, 0, 10, 10}};
  const int channels = l.components;
  for (const PixelRect& w : windows) {
    const ImageRegion got = store.read_rgb(path, w);
    int wrong = 0;
    for (int y = got.rect().y0; y < got.rect().y1; ++y)
      for (int x = got.rect().x0; x < got.rect().x1; ++x)
        for (int c = 0; c < 3; ++c) {
          const std::uint8_t code = expected[(static_cast<std::size_t>(y) * l.width + x) * channels + std::min(c, channels - 1)];
          if (got.pixel(x, y)[c] != srgb_to_linear(static_cast<float>(code) / 255.0f)) ++wrong;
        }
    EXPECT_EQ(wrong, 0) << l.name << " window at " << w.x0 << "," << w.y0;
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, JpegRowsLayouts, ::testing::ValuesIn(kLayouts),
                         [](const ::testing::TestParamInfo<JpegLayout>& info) { return info.param.name; });

TEST(JpegRows, ProgressiveJpegIsLeftToOpenImageIOAndReadTheSame) {
  TempDir dir;
  const JpegLayout l{"progressive", 400, 260, 3, 2, 2, 0, true};
  write_jpeg(dir / "p.jpg", l);
  EXPECT_FALSE(JpegRows::open(dir / "p.jpg"));
  const std::vector<std::uint8_t> expected = full_decode(dir / "p.jpg");
  ImageStore store;
  const ImageRegion got = store.read_rgb(dir / "p.jpg", {100, 200, 300, 260});
  EXPECT_EQ(got.pixel(150, 230)[1], srgb_to_linear(expected[(230 * 400 + 150) * 3 + 1] / 255.0f));
}

TEST(JpegRows, OtherFilesAreNotTaken) {
  TempDir dir;
  testing::write_coded_png(dir / "p.png", 20, 10, 1);
  EXPECT_FALSE(JpegRows::open(dir / "p.png"));
  EXPECT_FALSE(JpegRows::open(dir / "missing.jpg"));
}

TEST(JpegRows, TruncatedJpegFailsNamingTheFile) {
  TempDir dir;
  write_jpeg(dir / "t.jpg", {"t", 600, 400, 3, 2, 2, 0, false});
  std::filesystem::resize_file(dir / "t.jpg", std::filesystem::file_size(dir / "t.jpg") / 2);
  auto rows = JpegRows::open(dir / "t.jpg");  // the header is intact
  ASSERT_TRUE(rows);
  std::vector<std::uint8_t> out(rows->row_bytes() * 10);
  try {
    rows->read(390, 400, out.data());
    FAIL() << "no error";
  } catch (const JpegRowsError& e) {
    EXPECT_NE(std::string(e.what()).find("t.jpg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Premature end"), std::string::npos) << e.what();
  }
  ImageStore store;
  try {
    store.read_rgb(dir / "t.jpg", {0, 380, 600, 400});
    FAIL() << "no error";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("image '" + (dir / "t.jpg").string() + "': cannot read pixels"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace utx::scene
