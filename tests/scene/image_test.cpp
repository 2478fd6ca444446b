#include <cmath>
#include <cstdint>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene/image_store.h"
#include "scene/image_write.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

// A 4x3 image whose pixel (x, y) has linear value (x / 10, y / 10, 0.5).
std::vector<float> ramp(int w, int h) {
  std::vector<float> p;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) p.insert(p.end(), {x / 10.0f, y / 10.0f, 0.5f});
  return p;
}

TEST(SrgbCurve, MatchesTheStandardAtKnownPoints) {
  // IEC 61966-2-1: 0.5 encoded -> ((0.5 + 0.055) / 1.055)^2.4 = 0.21404; below 0.04045 it is linear.
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-5f);
  EXPECT_NEAR(srgb_to_linear(0.02f), 0.02f / 12.92f, 1e-7f);
  EXPECT_NEAR(linear_to_srgb(0.214041f), 0.5f, 1e-5f);
  EXPECT_FLOAT_EQ(srgb_to_linear(1.0f), 1.0f);
}

TEST(ImageStore, EightBitPngIsLinearisedExactlyAsTheCurve) {
  TempDir dir;
  write_image(dir / "r.png", 4, 3, 3, ramp(4, 3), Encoding::Srgb8);
  ImageStore store;
  const ImageInfo info = store.info(dir / "r.png");
  EXPECT_EQ(info.width, 4);
  EXPECT_EQ(info.height, 3);
  EXPECT_EQ(info.bits, 8);
  EXPECT_FALSE(info.linear);
  const ImageRegion all = store.read_rgb(dir / "r.png");
  // 8-bit quantisation of the sRGB code: within half a code value's slope.
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      EXPECT_NEAR(all.rgb(x, y).x(), x / 10.0f, 0.004f);
      EXPECT_NEAR(all.rgb(x, y).y(), y / 10.0f, 0.004f);
    }
  // The stored code for 0.5 linear is round(255 * 0.735357) = 188, which decodes to
  // ((188/255 + 0.055) / 1.055)^2.4.
  const float expected = std::pow((188.0f / 255.0f + 0.055f) / 1.055f, 2.4f);
  EXPECT_NEAR(all.rgb(0, 0).z(), expected, 1e-6f);
}

TEST(ImageStore, SixteenBitAndFloatAndWindowClipping) {
  TempDir dir;
  write_image(dir / "r16.png", 4, 3, 3, ramp(4, 3), Encoding::Srgb16);
  write_image(dir / "r.exr", 4, 3, 3, ramp(4, 3), Encoding::LinearFloat);
  ImageStore store;
  EXPECT_EQ(store.info(dir / "r16.png").bits, 16);
  EXPECT_TRUE(store.info(dir / "r.exr").linear);
  const ImageRegion w16 = store.read_rgb(dir / "r16.png", {2, 1, 10, 10});
  EXPECT_EQ(w16.rect().x0, 2);
  EXPECT_EQ(w16.rect().x1, 4);  // clipped to the image
  EXPECT_EQ(w16.rect().y1, 3);
  EXPECT_NEAR(w16.rgb(3, 2).x(), 0.3f, 2e-5f);
  const ImageRegion f = store.read_rgb(dir / "r.exr", {1, 1, 3, 3});
  EXPECT_FLOAT_EQ(f.rgb(2, 2).x(), 0.2f);
  EXPECT_FLOAT_EQ(f.rgb(1, 2).y(), 0.2f);
  // Bilinear at continuous coordinates: pixel centres at +0.5, so (2.0, 1.5) is halfway between x=1 and 2.
  EXPECT_NEAR(f.bilinear(2.0, 1.5).x(), 0.15f, 1e-6f);
}

TEST(ImageStore, GreyWithAlphaIsReadAsGreyNotAlpha) {
  TempDir dir;
  // Grey 0.5 linear with alpha 0.1.
  write_image(dir / "ga.png", 2, 1, 2, {0.5f, 0.1f, 0.5f, 0.1f}, Encoding::Srgb8);
  ImageStore store;
  const ImageRegion r = store.read_rgb(dir / "ga.png");
  EXPECT_NEAR(r.rgb(1, 0).x(), 0.5f, 0.004f);
  EXPECT_NEAR(r.rgb(1, 0).z(), 0.5f, 0.004f);
}

TEST(ImageStore, DepthChannelIsReadWithoutConversion) {
  TempDir dir;
  std::vector<float> depth = {1.5f, 2.5f, 1e6f, 0.25f};
  write_image(dir / "d.exr", 2, 2, 1, depth, Encoding::LinearFloat);
  ImageStore store;
  const ImageRegion r = store.read_channel(dir / "d.exr", {0, 0, 2, 2});
  EXPECT_EQ(r.channels(), 1);
  EXPECT_FLOAT_EQ(r.pixel(0, 1)[0], 1e6f);
  EXPECT_FLOAT_EQ(r.pixel(1, 1)[0], 0.25f);
}

TEST(ImageStore, ConcurrentReadsAgree) {
  TempDir dir;
  write_image(dir / "big.png", 300, 200, 3, ramp(300, 200), Encoding::Srgb8);
  ImageStore store(ImageStore::Options{1});
  const ImageRegion reference = store.read_rgb(dir / "big.png", {100, 50, 164, 114});
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 20; ++i)
        if (store.read_rgb(dir / "big.png", {100, 50, 164, 114}).data() != reference.data()) ++mismatches[t];
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches, std::vector<int>(4, 0));
}

TEST(ImageErrors, MissingAndUnreadableFilesNameTheFile) {
  TempDir dir;
  ImageStore store;
  try {
    store.info(dir / "absent.png");
    FAIL();
  } catch (const ImageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("absent.png"));
  }
  dir.write("junk.jpg", "this is not a jpeg");
  try {
    store.read_rgb(dir / "junk.jpg", {0, 0, 4, 4});
    FAIL();
  } catch (const ImageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("junk.jpg"));
  }
  EXPECT_THROW(probe_image(dir / "junk.jpg"), ImageError);
}

TEST(ImageWrite, BadBufferOrFolderLeavesNoFile) {
  TempDir dir;
  EXPECT_THROW(write_image(dir / "a.png", 4, 4, 3, std::vector<float>(5), Encoding::Srgb8), ImageError);
  EXPECT_THROW(write_image(dir / "missing" / "a.png", 2, 2, 3, std::vector<float>(12), Encoding::Srgb8), ImageError);
  EXPECT_THROW(write_image(dir / "a.unknownext", 2, 2, 3, std::vector<float>(12), Encoding::Srgb8), ImageError);
  EXPECT_EQ(dir.count_files(), 0u);
}

}  // namespace
}  // namespace utx::scene
