#pragma once
// Decoded rows of untiled 8/16-bit photos (JPEG, PNG, scanline TIFF), held as full-width strips of
// native samples under a memory cap, least recently used strip evicted first. A missing strip is
// read from the photo's decoded copy if it has one (scene/decoded_photo.h), else decoded: a
// sequential JPEG's by scene/jpeg_rows.h (the rows above skipped), any other photo's by
// OpenImageIO from its top.
//
// Why not OpenImageIO's ImageCache for these files: OIIO 2.4 reads an untiled file's virtual tile
// through ImageInput::read_scanlines with an explicit data type, which stages every strip in a
// freshly allocated 64 MiB buffer before copying it out. glibc serves that buffer by mmap, so each
// page the decoder writes is a page fault (docs/results.md counts them on medium). Decoding with
// read_native_scanlines straight into the strip that is kept avoids the faults and the copy. OIIO headers stay in strip_cache.cpp.

#include <cstddef>
#include <filesystem>
#include <memory>

#include "scene/image_store.h"

namespace utx::scene {

class DecodedPhoto;

class StripCache {
 public:
  struct Geometry {  // of one file, as found in its header
    int width = 0, height = 0, channels = 0;
    int sample_bytes = 1;  // 1 (8-bit) or 2 (16-bit)
  };

  // cap_bytes: decoded strips kept at most (a strip being read is kept alive by its readers).
  // strip_rows: rows per strip; 0 means one strip per photo.
  StripCache(std::size_t cap_bytes, int strip_rows, std::size_t max_open_files);
  ~StripCache();
  StripCache(const StripCache&) = delete;
  StripCache& operator=(const StripCache&) = delete;

  // Native samples of `rect` (inside the image), channels [0, channels), packed row by row, into
  // `out`, which holds rect.width() * rect.height() * channels samples. `geometry` is the file's
  // (ImageStore already has its header). Thread-safe; throws ImageError naming the file.
  void read(const std::filesystem::path& path, const Geometry& geometry, const PixelRect& rect, int channels,
            void* out) const;
  // Drops the file's strips and its decoded copy (after the file was rewritten).
  void invalidate(const std::filesystem::path& path) const;
  // Strips of `path` missing from the cache are read from `copy` (scene/decoded_photo.h) instead of
  // being decoded, while its shape matches the file's header.
  void use_copy(const std::filesystem::path& path, std::shared_ptr<const DecodedPhoto> copy) const;
  std::size_t bytes_in_use() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace utx::scene
