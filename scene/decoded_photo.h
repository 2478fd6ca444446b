#pragma once
// A photo decoded once into a file of strips, so that a window of it costs a read of the strips it
// covers instead of decoding the PNG (or progressive JPEG) from its top: PNG cannot start in the
// middle. DecodePhotos writes one per photo into OUT/global/photos; the strip cache reads them in
// place of the photo (scene/strip_cache.h).
//
// Each strip is stored raw (Codec::Raw) or as the difference of every sample from the one a pixel
// to its left, deflated (Codec::Deflate, libdeflate): photos are smooth along a row, so the
// differences deflate to about what the PNG holds.
//
// Layout (little-endian): a 64-byte header (magic "UTXSTRP1", the photo's size, channels, sample
// bytes, rows per strip, codec, and the stamp of the photo it was decoded from: file size and
// modification time), the stored strips back to back, a table of (stored bytes, checksum of the
// decoded samples) per strip, then the stored strips' total and a checksum of the header, the
// table and that total. A copy is taken only when its header names the photo as it is now and its
// size is exact; every strip is checked against its checksum when it is read and decoded.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace utx::scene {

class DecodedPhotoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // names the copy and what is wrong with it
};

// What identifies the photo a copy was made from.
struct PhotoStamp {
  std::uint64_t size = 0;
  std::int64_t mtime_ns = 0;
  bool operator==(const PhotoStamp&) const = default;
};
// Throws DecodedPhotoError naming the photo when it cannot be read.
PhotoStamp stamp_of_photo(const std::filesystem::path& photo);

class DecodedPhoto {
 public:
  struct Geometry {
    int width = 0, height = 0, channels = 0;
    int sample_bytes = 1;  // 1 (8-bit) or 2 (16-bit)
    int strip_rows = 64;
    std::size_t row_bytes() const { return static_cast<std::size_t>(width) * channels * sample_bytes; }
    int strips() const { return (height + strip_rows - 1) / strip_rows; }
  };

  enum class Codec : std::uint32_t { Raw = 0, Deflate = 1 };

  // Why write() made no copy, having written nothing.
  enum class NoCopy {
    NotAStripPhoto,  // tiled, float, or with per-channel formats: the strip cache never reads it
    NoRoom,          // the copy would leave less than keep_free_bytes free on its file system
  };

  // Decodes `photo` strip by strip into `copy` (written atomically: a failure leaves nothing) and
  // returns it, opened. Throws DecodedPhotoError naming the photo when it cannot be decoded, and
  // core::FileWriteError when the copy cannot be written. The free-space check assumes the raw
  // size whatever the codec (what a strip deflates to is known only once it is written).
  static std::variant<DecodedPhoto, NoCopy> write(const std::filesystem::path& photo, const std::filesystem::path& copy,
                                                  int strip_rows, std::uint64_t keep_free_bytes,
                                                  Codec codec = Codec::Deflate);

  // The copy, if it is complete and made from `photo` as it is now; nullopt otherwise, with the
  // reason in *why (empty when the copy does not exist).
  static std::optional<DecodedPhoto> open(const std::filesystem::path& copy, const std::filesystem::path& photo,
                                          std::string* why);

  const Geometry& geometry() const { return geometry_; }
  Codec codec() const { return codec_; }
  const std::filesystem::path& path() const { return path_; }
  std::uint64_t file_bytes() const { return file_bytes_; }

  // Native samples of rows [y0, y1) into `out` (row_bytes() per row), each strip read decoded
  // and checked against its checksum. Thread-safe (each call opens the file on its own). Throws
  // DecodedPhotoError naming the copy when it is unreadable or a strip does not match.
  void read_rows(int y0, int y1, std::uint8_t* out) const;

 private:
  struct StoredStrip {
    std::uint64_t offset = 0, bytes = 0;  // where in the file, as stored
    std::uint64_t checksum = 0;           // of the decoded samples
  };
  std::filesystem::path path_;
  Geometry geometry_;
  Codec codec_ = Codec::Raw;
  std::uint64_t file_bytes_ = 0;
  std::vector<StoredStrip> strips_;
};

// The checksum of a strip of samples: 64-bit, word by word in four lanes. Not core::Fnv1a64, the
// tree's hash for keys and manifests: strips are checked on every read, and FNV-1a goes a byte at
// a time (docs/results.md has the two speeds).
std::uint64_t strip_checksum(const std::uint8_t* data, std::size_t bytes);

}  // namespace utx::scene
