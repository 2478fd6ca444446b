#pragma once
// All photo and depth-map access behind one memory cap, so thousands of large photos can be
// referenced while only the parts of them in use are resident: untiled 8/16-bit photos as decoded
// strips (scene/strip_cache.h), everything else (depth maps) through OpenImageIO's ImageCache.
// OIIO headers stay in the .cpp files.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "scene/srgb.h"  // the photos' transfer functions, used with every read

namespace utx::scene {

class DecodedPhoto;

struct PixelRect {  // half-open: [x0, x1) x [y0, y1)
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

// A rectangle of a photo in linear RGB, addressed in the photo's own pixel coordinates.
class ImageRegion {
 public:
  ImageRegion() = default;
  ImageRegion(PixelRect rect, int channels, std::vector<float> pixels)
      : rect_(rect), channels_(channels), pixels_(std::move(pixels)) {}

  const PixelRect& rect() const { return rect_; }
  int channels() const { return channels_; }
  bool contains_pixel(int x, int y) const { return x >= rect_.x0 && y >= rect_.y0 && x < rect_.x1 && y < rect_.y1; }
  // Pixel (x, y) of the photo; must lie inside rect().
  const float* pixel(int x, int y) const {
    return &pixels_[(static_cast<std::size_t>(y - rect_.y0) * rect_.width() + (x - rect_.x0)) * channels_];
  }
  Eigen::Vector3f rgb(int x, int y) const {
    const float* p = pixel(x, y);
    return channels_ >= 3 ? Eigen::Vector3f(p[0], p[1], p[2]) : Eigen::Vector3f::Constant(p[0]);
  }
  // Bilinear lookup at continuous COLMAP coordinates (pixel centres at +0.5), clamped to the rect.
  // Inline: photo-consistency, the window means and Bake call it per sample, millions of times a tile.
  Eigen::Vector3f bilinear(double x, double y) const {
    if (rect_.empty()) return Eigen::Vector3f::Zero();
    const double fx = std::clamp(x - 0.5, static_cast<double>(rect_.x0), static_cast<double>(rect_.x1 - 1));
    const double fy = std::clamp(y - 0.5, static_cast<double>(rect_.y0), static_cast<double>(rect_.y1 - 1));
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    const int x1 = std::min(x0 + 1, rect_.x1 - 1), y1 = std::min(y0 + 1, rect_.y1 - 1);
    const float ax = static_cast<float>(fx - x0), ay = static_cast<float>(fy - y0);
    return (1 - ay) * ((1 - ax) * rgb(x0, y0) + ax * rgb(x1, y0)) + ay * ((1 - ax) * rgb(x0, y1) + ax * rgb(x1, y1));
  }
  const std::vector<float>& data() const { return pixels_; }

 private:
  PixelRect rect_;
  int channels_ = 0;
  std::vector<float> pixels_;
};

struct ImageInfo {
  int width = 0, height = 0, channels = 0;
  int bits = 8;
  bool linear = false;  // EXR/float data are linear; 8/16-bit files are taken as sRGB
};

class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // message names the file and the problem
};

class ImageStore {
 public:
  struct Options {
    // Memory cap of both caches together: a quarter for OIIO's (depth maps), the rest for strips.
    std::size_t cache_mib = 1024;
    // Untiled photos (JPEG, PNG) are cached in full-width strips of this many rows; 0 caches each
    // photo as one strip (see docs/scene-format.md for the measured trade-off).
    int strip_rows = 64;
  };
  ImageStore();
  explicit ImageStore(Options options);
  ~ImageStore();
  ImageStore(const ImageStore&) = delete;
  ImageStore& operator=(const ImageStore&) = delete;

  ImageInfo info(const std::filesystem::path& path) const;  // throws ImageError
  // The part of `rect` inside the image, as linear RGB (3 channels) float; sRGB inputs are
  // linearised. Thread-safe.
  ImageRegion read_rgb(const std::filesystem::path& path, PixelRect rect) const;
  ImageRegion read_rgb(const std::filesystem::path& path) const;  // whole image
  // First channel only, no colour conversion (depth maps).
  ImageRegion read_channel(const std::filesystem::path& path, PixelRect rect) const;
  // Drops a file from the cache (after it was rewritten), with its decoded copy.
  void invalidate(const std::filesystem::path& path) const;
  // From now on the strips of photo `path` are read from `copy` instead of being decoded
  // (scene/decoded_photo.h): the same samples, so the store's answers do not change. Thread-safe.
  void use_decoded_copy(const std::filesystem::path& path, std::shared_ptr<const DecodedPhoto> copy) const;
  int strip_rows() const;  // of the photo strips, as in Options (0: a photo is one strip)

  std::size_t cache_mib() const;
  std::size_t peak_cache_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads only the header of an image file (no cache involved): size, channels, bit depth.
// Throws ImageError naming the file when it is missing, unreadable or not a regular file (a FIFO,
// a device, a folder, a looping link: refused before the image library opens it).
ImageInfo probe_image(const std::filesystem::path& path);

}  // namespace utx::scene
