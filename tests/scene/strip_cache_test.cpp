// Photo strips (scene/strip_cache.h) behind ImageStore: windows read in any order, under a cap far
// below the photo's size, from several threads and files, give the photo's pixels.

#include <cmath>
#include <cstdint>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene/image_store.h"
#include "scene/image_write.h"
#include "scene/strip_cache.h"
#include "tests/scene/coded_photo.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

using testing::TempDir;
using testing::code_at;
using testing::wrong_pixels;
using testing::write_coded_png;

// A JPEG of smooth waves (JPEG's own kind of content; its exact decoded values are not known).
void write_wavy_jpeg(const std::filesystem::path& path, int w, int h) {
  std::vector<float> linear;
  linear.reserve(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) linear.push_back(0.5f + 0.4f * std::sin(0.05f * x + 0.03f * y + c));
  write_image(path, w, h, 3, linear, Encoding::Srgb8);
}

TEST(PhotoStrips, WindowsInAnyOrderUnderATinyCapGiveThePhotosPixels) {
  TempDir dir;
  // 400 x 1000 x 3 bytes = 1.14 MiB decoded, above the 1 MiB cap: strips are evicted on the way.
  write_coded_png(dir / "p.png", 400, 1000, 1);
  ImageStore::Options options;
  options.cache_mib = 1;
  options.strip_rows = 16;
  ImageStore store(options);
  // Bottom first (the decoder must go back to the top afterwards), windows across strip borders,
  // a single row and a single column, then the whole photo.
  const std::vector<PixelRect> windows = {{10, 950, 90, 1000}, {0, 0, 400, 20},  {300, 15, 301, 700},
                                          {50, 31, 350, 33},   {0, 999, 400, 1000}, {120, 400, 200, 640},
                                          {0, 0, 400, 1000}};
  for (const PixelRect& w : windows) {
    const ImageRegion region = store.read_rgb(dir / "p.png", w);
    EXPECT_EQ(region.rect().width() * region.rect().height(), w.width() * w.height());
    EXPECT_EQ(wrong_pixels(region, 1), 0) << "window " << w.x0 << "," << w.y0 << " " << w.width() << "x" << w.height();
  }
  EXPECT_LE(store.peak_cache_bytes(), std::size_t{1} << 20);
}

TEST(PhotoStrips, JpegWindowsEqualTheWholeDecodedPhoto) {
  TempDir dir;
  write_wavy_jpeg(dir / "p.jpg", 800, 600);
  const ImageRegion whole = ImageStore().read_rgb(dir / "p.jpg");
  ImageStore::Options options;
  options.cache_mib = 1;  // 1.37 MiB decoded: the windows below evict strips of earlier ones
  options.strip_rows = 8;
  ImageStore store(options);
  int mismatches = 0;
  for (const PixelRect& w : std::vector<PixelRect>{{0, 500, 800, 600}, {100, 0, 300, 50}, {700, 200, 800, 599},
                                                    {0, 100, 800, 520}, {5, 5, 6, 595}}) {
    const ImageRegion region = store.read_rgb(dir / "p.jpg", w);
    for (int y = w.y0; y < w.y1; ++y)
      for (int x = w.x0; x < w.x1; ++x) mismatches += region.rgb(x, y) != whole.rgb(x, y);
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(PhotoStrips, ManyFilesFromSeveralThreadsWithFewOpenDecoders) {
  TempDir dir;
  constexpr int kFiles = 5, kWidth = 120, kHeight = 90;
  for (int i = 0; i < kFiles; ++i) write_coded_png(dir / ("p" + std::to_string(i) + ".png"), kWidth, kHeight, i);
  // Two decoders open at most and a cap of about three photos: decoders of files other threads
  // read are closed and reopened, strips evicted while others are being copied.
  StripCache cache(3 * kWidth * kHeight * 3, /*strip_rows=*/8, /*max_open_files=*/2);
  const StripCache::Geometry geometry{kWidth, kHeight, 3, 1};
  std::vector<int> wrong(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      std::vector<std::uint8_t> samples;
      for (int round = 0; round < 30; ++round) {
        const int file = (round * (t + 1) + t) % kFiles;
        const int y0 = (round * 17 + t * 29) % (kHeight - 10);
        const PixelRect rect{3, y0, kWidth - 2, y0 + 10};
        samples.assign(static_cast<std::size_t>(rect.width()) * rect.height() * 3, 0);
        cache.read(dir / ("p" + std::to_string(file) + ".png"), geometry, rect, 3, samples.data());
        std::size_t i = 0;
        for (int y = rect.y0; y < rect.y1; ++y)
          for (int x = rect.x0; x < rect.x1; ++x)
            for (int c = 0; c < 3; ++c) wrong[t] += samples[i++] != code_at(x, y, c, file);
      }
    });
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(wrong, std::vector<int>(4, 0));
  EXPECT_LE(cache.bytes_in_use(), std::size_t{3} * kWidth * kHeight * 3);
}

TEST(PhotoStrips, ARewrittenPhotoIsReadAgainAfterInvalidate) {
  TempDir dir;
  write_coded_png(dir / "p.png", 40, 30, 1);
  ImageStore store;
  EXPECT_EQ(wrong_pixels(store.read_rgb(dir / "p.png"), 1), 0);
  write_coded_png(dir / "p.png", 64, 50, 2);  // another size and other values
  store.invalidate(dir / "p.png");
  const ImageRegion again = store.read_rgb(dir / "p.png");
  EXPECT_EQ(again.rect().width(), 64);
  EXPECT_EQ(again.rect().height(), 50);
  EXPECT_EQ(wrong_pixels(again, 2), 0);
}

TEST(PhotoStrips, ATruncatedPhotoIsAnErrorNamingTheFileWhereverItIsRead) {
  TempDir dir;
  write_wavy_jpeg(dir / "p.jpg", 200, 200);
  write_coded_png(dir / "p.png", 200, 200, 1);
  for (const char* name : {"p.jpg", "p.png"}) {
    // Keep the header and a third of the data: the size is known, the lower rows are not (libjpeg
    // alone would fill them with grey and call it a warning).
    std::filesystem::resize_file(dir / name, std::filesystem::file_size(dir / name) / 3);
    ImageStore store;
    for (const PixelRect& window : {PixelRect{0, 150, 200, 200}, PixelRect{0, 0, 20, 8}}) {
      try {
        store.read_rgb(dir / name, window);
        FAIL() << name << ": a truncated photo was read without an error (rows " << window.y0 << "..)";
      } catch (const ImageError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr(name));
      }
    }
  }
}

}  // namespace
}  // namespace utx::scene
