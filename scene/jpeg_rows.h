#pragma once
// Rows of a sequential JPEG decoded straight from the file, without a decoded copy on disk: rows
// above the first one asked are skipped with libjpeg-turbo's jpeg_skip_scanlines (entropy decoding
// only, no inverse DCT, no colour conversion), so a window near the bottom of a photo costs far
// less than decoding the photo from its top. The samples are those OpenImageIO's JPEG reader gives
// (the same library, the same settings: RGB or grey out, the default DCT and upsampling).
//
// Only sequential JPEGs with one (grey) or three (YCbCr or RGB) 8-bit components are taken: a
// progressive JPEG must be entropy-decoded whole before its first row comes out, so every restart
// would cost a full decode (those get a compressed copy, scene/decoded_photo.h), and CMYK photos
// are left to OpenImageIO. libjpeg headers stay in the .cpp.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace utx::scene {

class JpegRowsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // names the photo and what libjpeg found wrong
};

class JpegRows {
 public:
  // The photo, ready to decode, when it is a JPEG this reader decodes by rows; nullptr otherwise
  // (not a JPEG, progressive, CMYK, unreadable header: the caller's other path reports those).
  static std::unique_ptr<JpegRows> open(const std::filesystem::path& photo);
  ~JpegRows();
  JpegRows(const JpegRows&) = delete;
  JpegRows& operator=(const JpegRows&) = delete;

  int width() const;
  int height() const;
  int channels() const;  // 1 or 3
  std::size_t row_bytes() const { return static_cast<std::size_t>(width()) * channels(); }

  // Rows [y0, y1) into `out` (row_bytes() each). Going forward continues the decoder (skipping
  // the rows between); a row above its position starts it again from the file's top. A corrupt
  // or truncated file (which libjpeg reports as a warning, filling grey) throws JpegRowsError
  // naming the photo. Not thread-safe: one reader per thread, or a lock around it.
  void read(int y0, int y1, std::uint8_t* out);

 private:
  struct Decoder;
  explicit JpegRows(std::unique_ptr<Decoder> decoder);
  std::unique_ptr<Decoder> decoder_;
};

}  // namespace utx::scene
