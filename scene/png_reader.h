#pragma once
// A PNG reader for the photos DecodePhotos copies: 8- or 16-bit grey, grey + alpha, RGB or RGBA,
// not interlaced, without a palette or a tRNS chunk. It inflates the image with libdeflate and
// undoes the row filters itself (SSE2 for 3- and 4-byte pixels) instead of going through libpng
// and OpenImageIO, whose decoding was most of DecodePhotos' time on PNG photos. Samples come out as
// OpenImageIO gives them (16-bit ones in native byte order, alpha never multiplied in); every
// other PNG is left to OpenImageIO.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

namespace utx::scene {

class PngError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // names the file and what is wrong with it
};

class PngReader {
 public:
  // Reads the file and checks its chunks (not its pixels yet). nullopt when the file is not a
  // PNG or is one this reader does not take; throws PngError naming the file when it cannot be
  // read or is a damaged PNG (a chunk beyond the end of the file, a wrong chunk checksum).
  static std::optional<PngReader> open(const std::filesystem::path& file);
  // The same for a file's bytes already in memory; `file` only names it in messages.
  static std::optional<PngReader> parse(std::vector<std::uint8_t> bytes, const std::filesystem::path& file);

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  int sample_bytes() const { return sample_bytes_; }
  std::size_t row_bytes() const { return static_cast<std::size_t>(width_) * channels_ * sample_bytes_; }

  // Inflates and unfilters every row; throws PngError naming the file when the image data is
  // damaged (a bad checksum, too short or too long, a filter PNG does not define). A size that
  // the data could not hold even at deflate's largest ratio is refused before any allocation.
  void decode();
  // Row y of the decoded image, row_bytes() long (decode() first).
  const std::uint8_t* row(int y) const { return image_.data() + static_cast<std::size_t>(y) * (row_bytes() + 1) + 1; }

 private:
  std::filesystem::path file_;
  int width_ = 0, height_ = 0, channels_ = 0, sample_bytes_ = 1;
  std::vector<std::uint8_t> compressed_;  // the IDAT chunks' data, joined
  std::vector<std::uint8_t> image_;       // each row's filter byte, then the row: unfiltered in place
};

// One row's filter undone in place: `row` holds the row as stored (without its filter byte) and
// receives the pixels, `above` is the previous row's pixels (zeros for the first row),
// `pixel_bytes` the bytes of one pixel (1 to 8). Returns false for a filter type PNG does not
// define. The portable version is the reference the vectorised one is tested against.
bool unfilter_row(int filter, std::uint8_t* row, const std::uint8_t* above, std::size_t bytes, int pixel_bytes);
bool unfilter_row_portable(int filter, std::uint8_t* row, const std::uint8_t* above, std::size_t bytes, int pixel_bytes);

}  // namespace utx::scene
