#include "scene/decoded_photo.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>

#include <OpenImageIO/imageio.h>
#include <libdeflate.h>

#include "core/atomic_file.h"
#include "scene/png_reader.h"

namespace utx::scene {
namespace {

constexpr char kMagic[8] = {'U', 'T', 'X', 'S', 'T', 'R', 'P', '1'};
constexpr std::size_t kHeaderBytes = 64;
constexpr std::size_t kTableEntryBytes = 16;  // stored bytes, checksum
constexpr std::size_t kTrailerBytes = 16;     // stored strips' total, checksum
// libdeflate's default level: its fastest leaves copies a tenth larger than the PNGs they come
// from, for a third of the writing time, and reading is as fast either way (docs/results.md,
// "Photo store"). Copies are written once and kept across runs.
constexpr int kDeflateLevel = 6;
// Beyond these a header is taken for damage, not for a photo.
constexpr int kMaxSide = 1 << 20;
constexpr int kMaxChannels = 64;

std::uint64_t load64(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
std::uint32_t load32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
void store64(std::uint8_t* p, std::uint64_t v) { std::memcpy(p, &v, 8); }
void store32(std::uint8_t* p, std::uint32_t v) { std::memcpy(p, &v, 4); }

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser: every input bit reaches every output bit
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::array<std::uint8_t, kHeaderBytes> encode_header(const DecodedPhoto::Geometry& g, DecodedPhoto::Codec codec,
                                                     const PhotoStamp& source) {
  std::array<std::uint8_t, kHeaderBytes> h{};
  std::memcpy(h.data(), kMagic, sizeof kMagic);
  store32(h.data() + 8, static_cast<std::uint32_t>(g.width));
  store32(h.data() + 12, static_cast<std::uint32_t>(g.height));
  store32(h.data() + 16, static_cast<std::uint32_t>(g.channels));
  store32(h.data() + 20, static_cast<std::uint32_t>(g.sample_bytes));
  store32(h.data() + 24, static_cast<std::uint32_t>(g.strip_rows));
  store32(h.data() + 28, static_cast<std::uint32_t>(codec));
  store64(h.data() + 32, source.size);
  store64(h.data() + 40, static_cast<std::uint64_t>(source.mtime_ns));
  return h;
}

std::uint64_t trailer_checksum(const std::array<std::uint8_t, kHeaderBytes>& header, const std::vector<std::uint8_t>& table,
                               std::uint64_t stored_total) {
  std::vector<std::uint8_t> bytes(header.begin(), header.end());
  bytes.insert(bytes.end(), table.begin(), table.end());
  std::uint8_t total[8];
  store64(total, stored_total);
  bytes.insert(bytes.end(), total, total + 8);
  return strip_checksum(bytes.data(), bytes.size());
}

std::uint64_t raw_file_bytes(const DecodedPhoto::Geometry& g) {
  return kHeaderBytes + g.row_bytes() * static_cast<std::uint64_t>(g.height) +
         static_cast<std::uint64_t>(g.strips()) * kTableEntryBytes + kTrailerBytes;
}

// Each sample becomes its difference (mod 256, byte by byte) from the same byte of the pixel to its
// left: exactly reversible, and small where the photo is smooth.
void difference_rows(std::uint8_t* data, std::size_t rows, std::size_t row_bytes, std::size_t pixel_bytes) {
  for (std::size_t r = 0; r < rows; ++r) {
    std::uint8_t* row = data + r * row_bytes;
    for (std::size_t i = row_bytes; i-- > pixel_bytes;) row[i] = static_cast<std::uint8_t>(row[i] - row[i - pixel_bytes]);
  }
}
void undo_difference_rows(std::uint8_t* data, std::size_t rows, std::size_t row_bytes, std::size_t pixel_bytes) {
  for (std::size_t r = 0; r < rows; ++r) {
    std::uint8_t* row = data + r * row_bytes;
    for (std::size_t i = pixel_bytes; i < row_bytes; ++i) row[i] = static_cast<std::uint8_t>(row[i] + row[i - pixel_bytes]);
  }
}

struct FreeCompressor {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};
struct FreeDecompressor {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

[[noreturn]] void fail_copy(const std::filesystem::path& copy, const std::string& why) {
  throw DecodedPhotoError("decoded photo '" + copy.string() + "': " + why);
}

class Descriptor {  // closes on every path out
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

void read_exactly(int fd, std::uint8_t* out, std::size_t bytes, std::uint64_t offset, const std::filesystem::path& copy) {
  while (bytes > 0) {
    const ssize_t got = ::pread(fd, out, bytes, static_cast<off_t>(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) fail_copy(copy, std::strerror(errno));
    if (got == 0) fail_copy(copy, "shorter than its header says");
    out += got;
    bytes -= static_cast<std::size_t>(got);
    offset += static_cast<std::uint64_t>(got);
  }
}

}  // namespace

std::uint64_t strip_checksum(const std::uint8_t* data, std::size_t bytes) {
  constexpr std::uint64_t kPrime = 0x100000001b3ull;
  std::uint64_t lane[4] = {0x9e3779b97f4a7c15ull, 0xc2b2ae3d27d4eb4full, 0x165667b19e3779f9ull, 0xd6e8feb86659fd93ull};
  std::size_t i = 0;
  for (; i + 32 <= bytes; i += 32)
    for (int k = 0; k < 4; ++k) lane[k] = (lane[k] ^ load64(data + i + 8 * k)) * kPrime;
  std::uint64_t tail = 0xcbf29ce484222325ull;
  for (; i < bytes; ++i) tail = (tail ^ data[i]) * kPrime;
  std::uint64_t h = mix(bytes);
  for (int k = 0; k < 4; ++k) h = mix(h ^ lane[k]);
  return mix(h ^ tail);
}

PhotoStamp stamp_of_photo(const std::filesystem::path& photo) {
  struct stat st {};
  if (::stat(photo.c_str(), &st) != 0) throw DecodedPhotoError("photo '" + photo.string() + "': " + std::strerror(errno));
  return {static_cast<std::uint64_t>(st.st_size),
          static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + static_cast<std::int64_t>(st.st_mtim.tv_nsec)};
}

namespace {

// Where write() takes its rows from: the project's PNG reader for the PNGs it takes, OpenImageIO
// for the rest. Both give the same samples.
class PhotoRows {
 public:
  explicit PhotoRows(const std::filesystem::path& photo) : photo_(photo) {
    try {
      png_ = PngReader::open(photo);
    } catch (const PngError& e) {
      throw DecodedPhotoError(e.what());
    }
    if (png_) return;
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // as the strip cache decodes: alpha never multiplied in
    input_ = OIIO::ImageInput::open(photo.string(), &config);
    if (!input_) throw DecodedPhotoError("photo '" + photo.string() + "': cannot read (" + OIIO::geterror() + ")");
  }

  // nullopt for a photo the strip cache never reads as strips (tiled, float, per-channel formats).
  std::optional<DecodedPhoto::Geometry> geometry() const {
    DecodedPhoto::Geometry g;
    if (png_) {
      g.width = png_->width();
      g.height = png_->height();
      g.channels = png_->channels();
      g.sample_bytes = png_->sample_bytes();
      return g;
    }
    const OIIO::ImageSpec& spec = input_->spec();
    if (spec.tile_width != 0 || !spec.channelformats.empty() || spec.depth > 1 ||
        (spec.format != OIIO::TypeDesc::UINT8 && spec.format != OIIO::TypeDesc::UINT16))
      return std::nullopt;
    g.width = spec.width;
    g.height = spec.height;
    g.channels = spec.nchannels;
    g.sample_bytes = static_cast<int>(spec.format.size());
    return g;
  }

  // Rows are asked for top to bottom, once each.
  void read(int y0, int y1, std::uint8_t* out) {
    if (png_) {
      try {
        if (y0 == 0) png_->decode();
      } catch (const PngError& e) {
        throw DecodedPhotoError(e.what());
      }
      for (int y = y0; y < y1; ++y) {
        std::memcpy(out, png_->row(y), png_->row_bytes());
        out += png_->row_bytes();
      }
      return;
    }
    const int top = input_->spec().y;
    // libjpeg reports a truncated file as a warning with grey rows: taken as the failure it is.
    if (!input_->read_native_scanlines(0, 0, top + y0, top + y1, 0, out) || input_->has_error())
      throw DecodedPhotoError("photo '" + photo_.string() + "': cannot read pixels (" + input_->geterror() + ")");
  }

 private:
  std::filesystem::path photo_;
  std::optional<PngReader> png_;
  std::unique_ptr<OIIO::ImageInput> input_;
};

}  // namespace

std::variant<DecodedPhoto, DecodedPhoto::NoCopy> DecodedPhoto::write(const std::filesystem::path& photo,
                                                                    const std::filesystem::path& copy, int strip_rows,
                                                                    std::uint64_t keep_free_bytes, Codec codec) {
  const PhotoStamp source = stamp_of_photo(photo);
  PhotoRows rows(photo);
  const std::optional<Geometry> geometry = rows.geometry();
  if (!geometry) return NoCopy::NotAStripPhoto;
  Geometry g = *geometry;
  g.strip_rows = strip_rows > 0 ? strip_rows : std::max(1, g.height);
  if (g.width <= 0 || g.height <= 0 || g.width > kMaxSide || g.height > kMaxSide || g.channels <= 0 ||
      g.channels > kMaxChannels)
    throw DecodedPhotoError("photo '" + photo.string() + "': unsupported size " + std::to_string(g.width) + "x" +
                            std::to_string(g.height) + "x" + std::to_string(g.channels));
  std::error_code ec;
  const std::filesystem::space_info space = std::filesystem::space(copy.parent_path(), ec);
  if (!ec && space.available < raw_file_bytes(g) + keep_free_bytes) return NoCopy::NoRoom;
  const auto header = encode_header(g, codec, source);
  const std::size_t pixel_bytes = static_cast<std::size_t>(g.channels) * g.sample_bytes;
  const std::size_t strip_bytes = g.row_bytes() * static_cast<std::size_t>(std::min(g.strip_rows, g.height));
  std::vector<std::uint8_t> strip(strip_bytes), packed;
  std::unique_ptr<libdeflate_compressor, FreeCompressor> compressor;
  if (codec == Codec::Deflate) {
    compressor.reset(libdeflate_alloc_compressor(kDeflateLevel));
    if (!compressor) throw std::bad_alloc();
    packed.resize(libdeflate_deflate_compress_bound(compressor.get(), strip_bytes));
  }
  std::vector<StoredStrip> strips;
  std::vector<std::uint8_t> table;
  std::uint64_t offset = kHeaderBytes;
  core::write_file_atomically(copy, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(header.data()), header.size());
    for (int y0 = 0; y0 < g.height; y0 += g.strip_rows) {
      const int y1 = std::min(g.height, y0 + g.strip_rows);
      rows.read(y0, y1, strip.data());
      const std::size_t bytes = g.row_bytes() * static_cast<std::size_t>(y1 - y0);
      StoredStrip stored{offset, bytes, strip_checksum(strip.data(), bytes)};
      const std::uint8_t* data = strip.data();
      if (codec == Codec::Deflate) {
        difference_rows(strip.data(), static_cast<std::size_t>(y1 - y0), g.row_bytes(), pixel_bytes);
        stored.bytes = libdeflate_deflate_compress(compressor.get(), strip.data(), bytes, packed.data(), packed.size());
        if (stored.bytes == 0) fail_copy(copy, "a strip did not fit its compression bound");
        data = packed.data();
      }
      out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(stored.bytes));
      offset += stored.bytes;
      std::uint8_t entry[kTableEntryBytes];
      store64(entry, stored.bytes);
      store64(entry + 8, stored.checksum);
      table.insert(table.end(), entry, entry + kTableEntryBytes);
      strips.push_back(stored);
    }
    const std::uint64_t stored_total = offset - kHeaderBytes;
    out.write(reinterpret_cast<const char*>(table.data()), static_cast<std::streamsize>(table.size()));
    std::uint8_t trailer[kTrailerBytes];
    store64(trailer, stored_total);
    store64(trailer + 8, trailer_checksum(header, table, stored_total));
    out.write(reinterpret_cast<const char*>(trailer), kTrailerBytes);
  }, core::Durability::Unsynced);
  DecodedPhoto written;
  written.path_ = copy;
  written.geometry_ = g;
  written.codec_ = codec;
  written.file_bytes_ = offset + table.size() + kTrailerBytes;
  written.strips_ = std::move(strips);
  return written;
}

std::optional<DecodedPhoto> DecodedPhoto::open(const std::filesystem::path& copy, const std::filesystem::path& photo,
                                               std::string* why) {
  why->clear();
  std::error_code ec;
  if (!std::filesystem::exists(copy, ec)) return std::nullopt;
  const auto refuse = [&](const std::string& reason) -> std::optional<DecodedPhoto> {
    *why = "decoded photo '" + copy.string() + "' " + reason;
    return std::nullopt;
  };
  std::ifstream in(copy, std::ios::binary);
  std::array<std::uint8_t, kHeaderBytes> header{};
  if (!in.read(reinterpret_cast<char*>(header.data()), header.size())) return refuse("is shorter than its header");
  if (std::memcmp(header.data(), kMagic, sizeof kMagic) != 0) return refuse("is not a decoded photo (wrong magic)");
  Geometry g;
  g.width = static_cast<int>(load32(header.data() + 8));
  g.height = static_cast<int>(load32(header.data() + 12));
  g.channels = static_cast<int>(load32(header.data() + 16));
  g.sample_bytes = static_cast<int>(load32(header.data() + 20));
  g.strip_rows = static_cast<int>(load32(header.data() + 24));
  const std::uint32_t codec = load32(header.data() + 28);
  if (g.width <= 0 || g.height <= 0 || g.width > kMaxSide || g.height > kMaxSide || g.channels <= 0 ||
      g.channels > kMaxChannels || (g.sample_bytes != 1 && g.sample_bytes != 2) || g.strip_rows <= 0 ||
      codec > static_cast<std::uint32_t>(Codec::Deflate))
    return refuse("has a damaged header");
  const PhotoStamp recorded{load64(header.data() + 32), static_cast<std::int64_t>(load64(header.data() + 40))};
  PhotoStamp now;
  try {
    now = stamp_of_photo(photo);
  } catch (const DecodedPhotoError& e) {
    return refuse(std::string("cannot be checked: ") + e.what());
  }
  if (!(recorded == now)) return std::nullopt;  // the photo changed: an outdated copy, not a damaged one
  const std::uint64_t size = std::filesystem::file_size(copy, ec);
  const std::uint64_t table_bytes = static_cast<std::uint64_t>(g.strips()) * kTableEntryBytes;
  if (ec || size < kHeaderBytes + table_bytes + kTrailerBytes)
    return refuse("has " + std::to_string(ec ? 0 : size) + " bytes, too few for its header's " +
                  std::to_string(g.strips()) + " strips");
  std::uint8_t trailer[kTrailerBytes];
  in.seekg(static_cast<std::streamoff>(size - kTrailerBytes));
  if (!in.read(reinterpret_cast<char*>(trailer), kTrailerBytes)) return refuse("has an unreadable checksum table");
  const std::uint64_t stored_total = load64(trailer);
  const std::uint64_t expected = kHeaderBytes + stored_total + table_bytes + kTrailerBytes;
  if (stored_total > size || size != expected)
    return refuse("has " + std::to_string(size) + " bytes, its header and trailer say " + std::to_string(expected));
  std::vector<std::uint8_t> table(table_bytes);
  in.seekg(static_cast<std::streamoff>(kHeaderBytes + stored_total));
  if (!in.read(reinterpret_cast<char*>(table.data()), static_cast<std::streamsize>(table.size())))
    return refuse("has an unreadable checksum table");
  if (load64(trailer + 8) != trailer_checksum(header, table, stored_total))
    return refuse("has a damaged header or checksum table");
  DecodedPhoto result;
  result.path_ = copy;
  result.geometry_ = g;
  result.codec_ = static_cast<Codec>(codec);
  result.file_bytes_ = size;
  std::uint64_t offset = kHeaderBytes;
  for (int s = 0; s < g.strips(); ++s) {
    const std::uint8_t* entry = table.data() + static_cast<std::size_t>(s) * kTableEntryBytes;
    result.strips_.push_back({offset, load64(entry), load64(entry + 8)});
    offset += load64(entry);
  }
  if (offset != kHeaderBytes + stored_total) return refuse("has a damaged header or checksum table");
  return result;
}

void DecodedPhoto::read_rows(int y0, int y1, std::uint8_t* out) const {
  const Geometry& g = geometry_;
  if (y0 < 0 || y1 > g.height || y0 >= y1) fail_copy(path_, "rows " + std::to_string(y0) + ".." + std::to_string(y1) + " asked");
  const Descriptor fd(::open(path_.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) fail_copy(path_, std::strerror(errno));
  const std::size_t row = g.row_bytes();
  const std::size_t pixel_bytes = static_cast<std::size_t>(g.channels) * g.sample_bytes;
  std::vector<std::uint8_t> partial;  // a strip that [y0, y1) covers only in part
  std::vector<std::uint8_t> packed;   // a deflated strip as stored
  std::unique_ptr<libdeflate_decompressor, FreeDecompressor> decompressor;
  for (int s = y0 / g.strip_rows; s <= (y1 - 1) / g.strip_rows; ++s) {
    const StoredStrip& stored = strips_[static_cast<std::size_t>(s)];
    const int sy0 = s * g.strip_rows, sy1 = std::min(g.height, sy0 + g.strip_rows);
    const std::size_t rows = static_cast<std::size_t>(sy1 - sy0);
    const std::size_t bytes = row * rows;
    const bool whole = sy0 >= y0 && sy1 <= y1;
    std::uint8_t* target = out + (static_cast<std::size_t>(std::max(sy0, y0) - y0)) * row;
    if (!whole) {
      partial.resize(bytes);
      target = partial.data();
    }
    if (codec_ == Codec::Raw) {
      if (stored.bytes != bytes) fail_copy(path_, "strip " + std::to_string(s) + " has the wrong size");
      read_exactly(fd.get(), target, bytes, stored.offset, path_);
    } else {
      if (!decompressor) decompressor.reset(libdeflate_alloc_decompressor());
      if (!decompressor) throw std::bad_alloc();
      packed.resize(stored.bytes);
      read_exactly(fd.get(), packed.data(), stored.bytes, stored.offset, path_);
      if (libdeflate_deflate_decompress(decompressor.get(), packed.data(), packed.size(), target, bytes, nullptr) !=
          LIBDEFLATE_SUCCESS)
        fail_copy(path_, "strip " + std::to_string(s) + " does not inflate to its size");
      undo_difference_rows(target, rows, row, pixel_bytes);
    }
    if (strip_checksum(target, bytes) != stored.checksum)
      fail_copy(path_, "strip " + std::to_string(s) + " does not match its checksum");
    if (!whole) {
      const int from = std::max(sy0, y0), to = std::min(sy1, y1);
      std::memcpy(out + static_cast<std::size_t>(from - y0) * row, partial.data() + static_cast<std::size_t>(from - sy0) * row,
                  static_cast<std::size_t>(to - from) * row);
    }
  }
}

}  // namespace utx::scene
