// Decoded copies of photos (scene/decoded_photo.h) read through ImageStore: the photo's own
// samples in any window, a damaged strip never reaches a reader, and a copy of another version
// of the photo is never taken.

#include <cmath>
#include <cstdint>
#include <fstream>
#include <variant>

#include <gtest/gtest.h>

#include "scene/decoded_photo.h"
#include "scene/image_store.h"
#include "scene/image_write.h"
#include "tests/scene/coded_photo.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

using testing::TempDir;
using testing::wrong_pixels;
using testing::write_coded_png;

ImageStore::Options small_store() {
  ImageStore::Options options;
  options.cache_mib = 1;   // below the decoded photo: strips are evicted and read again
  options.strip_rows = 24;  // not the copy's 16: cache strips cover copy strips in part
  return options;
}

bool wrote(const std::variant<DecodedPhoto, DecodedPhoto::NoCopy>& made) { return std::holds_alternative<DecodedPhoto>(made); }

std::shared_ptr<const DecodedPhoto> open_copy(const std::filesystem::path& copy, const std::filesystem::path& photo) {
  std::string why;
  auto opened = DecodedPhoto::open(copy, photo, &why);
  EXPECT_TRUE(opened.has_value()) << why;
  return opened ? std::make_shared<const DecodedPhoto>(std::move(*opened)) : nullptr;
}

void flip_byte(const std::filesystem::path& file, std::uint64_t offset) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char byte = 0;
  f.read(&byte, 1);
  byte = static_cast<char>(byte ^ 0x5a);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&byte, 1);
}

const std::vector<PixelRect> kWindows = {{10, 950, 90, 1000}, {0, 0, 400, 20},     {300, 15, 301, 700},
                                         {50, 31, 350, 33},   {0, 999, 400, 1000}, {0, 0, 400, 1000}};

TEST(DecodedPhoto, WindowsReadFromTheCopyAreThePhotosPixels) {
  TempDir dir;
  write_coded_png(dir / "p.png", 400, 1000, 1);
  ASSERT_TRUE(wrote(DecodedPhoto::write(dir / "p.png", dir / "p.rows", 16, 0)));
  auto copy = open_copy(dir / "p.rows", dir / "p.png");
  ASSERT_TRUE(copy);
  EXPECT_EQ(copy->geometry().width, 400);
  EXPECT_EQ(copy->geometry().height, 1000);
  EXPECT_EQ(copy->geometry().channels, 3);
  EXPECT_EQ(copy->file_bytes(), std::filesystem::file_size(dir / "p.rows"));
  ImageStore store(small_store());
  store.use_decoded_copy(dir / "p.png", copy);
  for (const PixelRect& w : kWindows)
    EXPECT_EQ(wrong_pixels(store.read_rgb(dir / "p.png", w), 1), 0) << "window at " << w.x0 << "," << w.y0;
}

TEST(DecodedPhoto, TheStoreReadsTheCopyInsteadOfDecoding) {
  TempDir dir;
  // A copy of another photo of the same size, registered for p.png: what comes back is the copy's.
  write_coded_png(dir / "p.png", 400, 1000, 1);
  write_coded_png(dir / "q.png", 400, 1000, 2);
  ASSERT_TRUE(wrote(DecodedPhoto::write(dir / "q.png", dir / "q.rows", 16, 0)));
  ImageStore store(small_store());
  store.use_decoded_copy(dir / "p.png", open_copy(dir / "q.rows", dir / "q.png"));
  EXPECT_EQ(wrong_pixels(store.read_rgb(dir / "p.png", {0, 500, 400, 600}), 2), 0);
  // Invalidating the photo (it was rewritten) drops the copy: the photo itself is read again.
  store.invalidate(dir / "p.png");
  EXPECT_EQ(wrong_pixels(store.read_rgb(dir / "p.png", {0, 500, 400, 600}), 1), 0);
}

TEST(DecodedPhoto, JpegCopyHoldsTheSamplesTheDecoderGives) {
  TempDir dir;
  std::vector<float> linear;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 500; ++x)
      for (int c = 0; c < 3; ++c) linear.push_back(0.5f + 0.4f * std::sin(0.05f * x + 0.03f * y + c));
  write_image(dir / "w.jpg", 500, 300, 3, linear, Encoding::Srgb8);
  ASSERT_TRUE(wrote(DecodedPhoto::write(dir / "w.jpg", dir / "w.rows", 64, 0)));
  ImageStore decoding(small_store()), copying(small_store());
  copying.use_decoded_copy(dir / "w.jpg", open_copy(dir / "w.rows", dir / "w.jpg"));
  for (const PixelRect& w : std::vector<PixelRect>{{0, 250, 500, 300}, {17, 3, 480, 299}})
    EXPECT_EQ(decoding.read_rgb(dir / "w.jpg", w).data(), copying.read_rgb(dir / "w.jpg", w).data());
}

TEST(DecodedPhoto, DamagedStripIsNeverReadAndTheCopyIsRemoved) {
  TempDir dir;
  write_coded_png(dir / "p.png", 400, 1000, 1);
  ASSERT_TRUE(wrote(DecodedPhoto::write(dir / "p.png", dir / "p.rows", 16, 0, DecodedPhoto::Codec::Raw)));
  auto copy = open_copy(dir / "p.rows", dir / "p.png");  // checked before the damage
  ASSERT_TRUE(copy);
  flip_byte(dir / "p.rows", 64 + 400 * 3 * 700 + 5);  // row 700, in strip 43
  ImageStore store(small_store());
  store.use_decoded_copy(dir / "p.png", copy);
  EXPECT_EQ(wrong_pixels(store.read_rgb(dir / "p.png", {0, 690, 400, 710}), 1), 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "p.rows"));
  EXPECT_EQ(wrong_pixels(store.read_rgb(dir / "p.png"), 1), 0);
  EXPECT_THROW(copy->read_rows(0, 16, std::vector<std::uint8_t>(400 * 3 * 16).data()), DecodedPhotoError);
}

TEST(DecodedPhoto, DamagedDeflatedStripIsNeverReadAndTheCopyIsRemoved) {
  TempDir dir;
  write_coded_png(dir / "p.png", 400, 1000, 1);
  ASSERT_TRUE(wrote(DecodedPhoto::write(dir / "p.png", dir / "p.rows", 16, 0, DecodedPhoto::Codec::Deflate)));
  auto copy = open_copy(dir / "p.rows", dir / "p.png");
  ASSERT_TRUE(copy);
  EXPECT_EQ(copy->codec(), DecodedPhoto::Codec::Deflate);
  flip_byte(dir / "p.rows", std::filesystem::file_size(dir / "p.rows") / 2);  // inside some strip's deflated bytes
  ImageStore store(small_store());
  store.use_decoded_copy(dir / "p.png", copy);
  EXPECT_EQ(wrong_pixels(store.read_rgb(dir / "p.png"), 1), 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "p.rows"));
}

TEST(DecodedPhoto, DeflatedCopyIsSmallerThanTheRawOneAndHoldsTheSameSamples) {
  TempDir dir;
  // A 16-bit grey + alpha photo: the differences go byte by byte across 4-byte pixels.
  std::vector<float> linear;
  for (int y = 0; y < 70; ++y)
    for (int x = 0; x < 90; ++x) {
      linear.push_back(0.5f + 0.3f * std::sin(0.07f * x + 0.05f * y));
      linear.push_back(x < 45 ? 0.25f : 1.0f);
    }
  write_image(dir / "g.png", 90, 70, 2, linear, Encoding::Srgb16);
  ASSERT_TRUE(wrote(DecodedPhoto::write(dir / "g.png", dir / "raw", 16, 0, DecodedPhoto::Codec::Raw)));
  ASSERT_TRUE(wrote(DecodedPhoto::write(dir / "g.png", dir / "deflated", 16, 0, DecodedPhoto::Codec::Deflate)));
  auto raw = open_copy(dir / "raw", dir / "g.png");
  auto deflated = open_copy(dir / "deflated", dir / "g.png");
  ASSERT_TRUE(raw && deflated);
  EXPECT_EQ(raw->geometry().sample_bytes, 2);
  EXPECT_LT(deflated->file_bytes(), raw->file_bytes() / 2);
  EXPECT_EQ(deflated->file_bytes(), std::filesystem::file_size(dir / "deflated"));
  const std::size_t row = raw->geometry().row_bytes();
  for (const auto& [y0, y1] : std::vector<std::pair<int, int>>{{0, 70}, {5, 6}, {15, 33}, {69, 70}}) {
    std::vector<std::uint8_t> a(row * (y1 - y0)), b(row * (y1 - y0));
    raw->read_rows(y0, y1, a.data());
    deflated->read_rows(y0, y1, b.data());
    EXPECT_EQ(a, b) << "rows " << y0 << ".." << y1;
  }
}

TEST(DecodedPhoto, OnlyACompleteCopyOfThePhotoAsItIsNowIsTaken) {
  TempDir dir;
  write_coded_png(dir / "p.png", 64, 40, 1);
  std::string why;
  EXPECT_FALSE(DecodedPhoto::open(dir / "p.rows", dir / "p.png", &why));
  EXPECT_TRUE(why.empty()) << "no copy yet is not damage: " << why;

  ASSERT_TRUE(wrote(DecodedPhoto::write(dir / "p.png", dir / "p.rows", 16, 0)));
  ASSERT_TRUE(DecodedPhoto::open(dir / "p.rows", dir / "p.png", &why)) << why;

  // A damaged checksum table (its last entry, before the 16-byte trailer) is refused, naming the copy.
  const std::uint64_t size = std::filesystem::file_size(dir / "p.rows");
  flip_byte(dir / "p.rows", size - 20);
  EXPECT_FALSE(DecodedPhoto::open(dir / "p.rows", dir / "p.png", &why));
  EXPECT_NE(why.find("p.rows"), std::string::npos) << why;
  EXPECT_NE(why.find("checksum"), std::string::npos) << why;

  // A truncated copy: refused with its size.
  ASSERT_TRUE(wrote(DecodedPhoto::write(dir / "p.png", dir / "p.rows", 16, 0)));
  std::filesystem::resize_file(dir / "p.rows", size - 100);
  EXPECT_FALSE(DecodedPhoto::open(dir / "p.rows", dir / "p.png", &why));
  EXPECT_NE(why.find(std::to_string(size - 100) + " bytes"), std::string::npos) << why;

  // Not a copy at all.
  std::ofstream(dir / "p.rows", std::ios::binary) << std::string(200, 'x');
  EXPECT_FALSE(DecodedPhoto::open(dir / "p.rows", dir / "p.png", &why));
  EXPECT_NE(why.find("magic"), std::string::npos) << why;

  // The photo rewritten after the copy was made (another size in bytes): an outdated copy.
  ASSERT_TRUE(wrote(DecodedPhoto::write(dir / "p.png", dir / "p.rows", 16, 0)));
  write_coded_png(dir / "p.png", 64, 41, 1);
  EXPECT_FALSE(DecodedPhoto::open(dir / "p.rows", dir / "p.png", &why));
  EXPECT_TRUE(why.empty()) << why;
}

TEST(DecodedPhoto, FloatImagesGetNoCopy) {
  TempDir dir;
  write_image(dir / "d.exr", 32, 16, 1, std::vector<float>(32 * 16, 2.5f), Encoding::LinearFloat);
  const auto made = DecodedPhoto::write(dir / "d.exr", dir / "d.rows", 16, 0);
  ASSERT_TRUE(std::holds_alternative<DecodedPhoto::NoCopy>(made));
  EXPECT_EQ(std::get<DecodedPhoto::NoCopy>(made), DecodedPhoto::NoCopy::NotAStripPhoto);
  EXPECT_FALSE(std::filesystem::exists(dir / "d.rows"));
}

TEST(DecodedPhoto, UnreadablePhotoIsAnErrorNamingIt) {
  TempDir dir;
  std::ofstream(dir / "bad.png", std::ios::binary) << "not a png";
  try {
    DecodedPhoto::write(dir / "bad.png", dir / "bad.rows", 16, 0);
    FAIL() << "no error";
  } catch (const DecodedPhotoError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.rows"));
}

TEST(DecodedPhoto, ChecksumSeesOneChangedBitAnywhere) {
  std::vector<std::uint8_t> data(1000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 37);
  const std::uint64_t base = strip_checksum(data.data(), data.size());
  for (std::size_t i = 0; i < data.size(); i += 7)
    for (int bit = 0; bit < 8; bit += 3) {
      data[i] ^= static_cast<std::uint8_t>(1 << bit);
      EXPECT_NE(strip_checksum(data.data(), data.size()), base) << "byte " << i << " bit " << bit;
      data[i] ^= static_cast<std::uint8_t>(1 << bit);
    }
  EXPECT_NE(strip_checksum(data.data(), data.size() - 1), base);
}

}  // namespace
}  // namespace utx::scene
