#include "scene/image_store.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <unordered_map>

#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/typedesc.h>
#include <OpenImageIO/ustring.h>

#include "core/input_file.h"
#include "scene/srgb8_to_linear.h"
#include "scene/strip_cache.h"

namespace utx::scene {

namespace {

const std::vector<float>& srgb16_table() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536);
    for (int i = 0; i < 65536; ++i) t[i] = srgb_to_linear(static_cast<float>(i) / 65535.0f);
    return t;
  }();
  return table;
}

enum class Storage { UInt8, UInt16, Float };

Storage storage_of(const OIIO::TypeDesc& format) {
  if (format.basetype == OIIO::TypeDesc::UINT8 || format.basetype == OIIO::TypeDesc::INT8) return Storage::UInt8;
  if (format.basetype == OIIO::TypeDesc::UINT16 || format.basetype == OIIO::TypeDesc::INT16) return Storage::UInt16;
  return Storage::Float;
}

PixelRect clip(PixelRect rect, int width, int height) {
  rect.x0 = std::clamp(rect.x0, 0, width);
  rect.x1 = std::clamp(rect.x1, rect.x0, width);
  rect.y0 = std::clamp(rect.y0, 0, height);
  rect.y1 = std::clamp(rect.y1, rect.y0, height);
  return rect;
}

}  // namespace

struct ImageStore::Impl {
  OIIO::ImageCache* cache = nullptr;  // depth maps, float and tiled images
  std::unique_ptr<StripCache> strips;  // untiled 8/16-bit photos
  std::size_t cache_mib = 0;
  int strip_rows = 0;
  mutable std::atomic<std::size_t> peak_bytes{0};

  // Every read gets a Perthread of its own. OIIO's implicit per-thread info outlives the cache it
  // was made for: with several ImageStores in one process (one per run, per test), a TBB worker's
  // stale micro-cache tile is released into the wrong cache, which aborts in ~ImageCacheTile
  // ('m_mem_used >= 0') or crashes.
  bool read_pixels(const OIIO::ustring& name, const PixelRect& r, int channels, OIIO::TypeDesc type, void* out) const {
    OIIO::ImageCache::Perthread* thread_info = cache->create_thread_info();
    OIIO::ImageCache::ImageHandle* handle = cache->get_image_handle(name, thread_info);
    const bool ok = handle != nullptr && cache->get_pixels(handle, thread_info, 0, 0, r.x0, r.x1, r.y0, r.y1, 0, 1, 0,
                                                           channels, type, out);
    cache->destroy_thread_info(thread_info);
    return ok;
  }

  void record_peak() const {
    long long used = 0;
    if (!cache->getattribute("stat:cache_memory_used", OIIO::TypeDesc::INT64, &used)) used = 0;
    const std::size_t now = static_cast<std::size_t>(used) + strips->bytes_in_use();
    std::size_t seen = peak_bytes.load();
    while (now > seen && !peak_bytes.compare_exchange_weak(seen, now)) {
    }
  }

  // What the reads need of a file's header. Asked on every read of every window, band and strip,
  // so it is kept per path (until invalidate) rather than copied out of OIIO's spec each time.
  struct Layout {
    int width = 0, height = 0, channels = 0;
    OIIO::TypeDesc format;
    bool strip_cached = false;  // untiled 8/16-bit samples of one format: read through `strips`
  };
  mutable std::shared_mutex layouts_mutex;
  mutable std::unordered_map<std::string, Layout> layouts;

  Layout layout(const std::filesystem::path& path) const {
    const std::string key = path.string();
    {
      std::shared_lock lock(layouts_mutex);
      if (auto it = layouts.find(key); it != layouts.end()) return it->second;
    }
    const OIIO::ImageSpec s = spec(path);
    Layout l;
    l.width = s.width;
    l.height = s.height;
    l.channels = s.nchannels;
    l.format = s.format;
    l.strip_cached = s.tile_width == 0 && s.channelformats.empty() &&
                     (s.format == OIIO::TypeDesc::UINT8 || s.format == OIIO::TypeDesc::UINT16);
    std::unique_lock lock(layouts_mutex);
    layouts.insert_or_assign(key, l);
    return l;
  }

  void forget_layout(const std::filesystem::path& path) const {
    std::unique_lock lock(layouts_mutex);
    layouts.erase(path.string());
  }

  // With its own Perthread too: a lookup by name through the implicit one can meet a file entry of
  // a destroyed ImageStore's cache and wait for ever on that entry's freed mutex.
  OIIO::ImageSpec spec(const std::filesystem::path& path) const {
    OIIO::ImageSpec s;
    OIIO::ImageCache::Perthread* thread_info = cache->create_thread_info();
    OIIO::ImageCache::ImageHandle* handle = cache->get_image_handle(OIIO::ustring(path.string()), thread_info);
    const bool ok = handle != nullptr && cache->get_imagespec(handle, thread_info, s, 0, 0, /*native=*/true);
    cache->destroy_thread_info(thread_info);
    if (!ok) {
      std::string why = cache->geterror();
      if (const std::string problem = core::input_file_problem(path); !problem.empty()) why = problem;
      throw ImageError("image '" + path.string() + "': cannot read (" + why + ")");
    }
    return s;
  }
};

ImageInfo probe_image(const std::filesystem::path& path) {
  // Before OpenImageIO opens it: its format probe waits for ever on a FIFO, reads a device without
  // end and calls a folder an empty file.
  if (const std::string problem = core::input_file_problem(path); !problem.empty())
    throw ImageError("image '" + path.string() + "': " + problem);
  auto input = OIIO::ImageInput::open(path.string());
  if (!input) throw ImageError("image '" + path.string() + "': cannot read (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& s = input->spec();
  ImageInfo out;
  out.width = s.width;
  out.height = s.height;
  out.channels = s.nchannels;
  out.bits = static_cast<int>(s.format.size() * 8);
  out.linear = storage_of(s.format) == Storage::Float;
  input->close();
  return out;
}

ImageStore::ImageStore() : ImageStore(Options{}) {}

ImageStore::ImageStore(Options options) : impl_(std::make_unique<Impl>()) {
  // Decode EXR tiles in the reading thread. OpenEXR's own pool hands every 64x64 depth-map tile to
  // a worker and waits on a semaphore; with our readers already one per core that hand-off was
  // more than half of a cold depth-window read (docs/changelog.md).
  // The setting is process-wide (an OIIO global), and -1 is OIIO's value for "no OpenEXR pool".
  OIIO::attribute("exr_threads", -1);
  impl_->cache = OIIO::ImageCache::create(/*shared=*/false);
  impl_->cache_mib = options.cache_mib;
  impl_->strip_rows = std::max(0, options.strip_rows);
  // A quarter of the cap for OIIO's cache (a tile's depth-map windows), the rest for photo strips.
  const std::size_t oiio_mib = std::max<std::size_t>(1, options.cache_mib / 4);
  const std::size_t strip_mib = std::max<std::size_t>(1, options.cache_mib - options.cache_mib / 4);
  impl_->strips = std::make_unique<StripCache>(strip_mib << 20, options.strip_rows, /*max_open_files=*/64);
  impl_->cache->attribute("max_memory_MB", static_cast<float>(oiio_mib));
  // Untiled float images (rare as photos) still go through OIIO: virtual tiles keep residency
  // proportional to what is read. MIP levels are never used.
  impl_->cache->attribute("autotile", 256);
  impl_->cache->attribute("autoscanline", 0);
  impl_->cache->attribute("automip", 0);
  impl_->cache->attribute("max_open_files", 64);
  // PNG/TIFF alpha would otherwise be premultiplied into the colour on read.
  impl_->cache->attribute("unassociatedalpha", 1);
}

ImageStore::~ImageStore() { OIIO::ImageCache::destroy(impl_->cache); }

ImageInfo ImageStore::info(const std::filesystem::path& path) const {
  const Impl::Layout s = impl_->layout(path);
  ImageInfo out;
  out.width = s.width;
  out.height = s.height;
  out.channels = s.channels;
  out.bits = static_cast<int>(s.format.size() * 8);
  out.linear = storage_of(s.format) == Storage::Float;
  return out;
}

ImageRegion ImageStore::read_rgb(const std::filesystem::path& path, PixelRect rect) const {
  const Impl::Layout s = impl_->layout(path);
  const PixelRect r = clip(rect, s.width, s.height);
  // Grey (+ alpha) photos are read as grey and replicated; alpha is never colour.
  const int channels = s.channels >= 3 ? 3 : 1;
  const std::size_t count = static_cast<std::size_t>(r.width()) * r.height();
  std::vector<float> rgb(count * 3, 0.0f);
  if (count == 0) return ImageRegion(r, 3, std::move(rgb));

  const OIIO::ustring name(path.string());
  auto fetch = [&](OIIO::TypeDesc type, void* out) {
    if (s.strip_cached) {
      const StripCache::Geometry geometry{s.width, s.height, s.channels, static_cast<int>(s.format.size())};
      impl_->strips->read(path, geometry, r, channels, out);
      return;
    }
    if (!impl_->read_pixels(name, r, channels, type, out)) {
      throw ImageError("image '" + path.string() + "': cannot read pixels (" + impl_->cache->geterror() + ")");
    }
  };
  auto expand = [&](auto&& value_of) {  // value_of(i) -> linear value of sample i
    for (std::size_t p = 0; p < count; ++p)
      for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = value_of(p * channels + std::min(c, channels - 1));
  };
  switch (storage_of(s.format)) {
    case Storage::UInt8: {
      std::vector<std::uint8_t> raw(count * channels);
      fetch(OIIO::TypeDesc::UINT8, raw.data());
      const auto& table = srgb8_to_linear_table();
      expand([&](std::size_t i) { return table[raw[i]]; });
      break;
    }
    case Storage::UInt16: {
      std::vector<std::uint16_t> raw(count * channels);
      fetch(OIIO::TypeDesc::UINT16, raw.data());
      const auto& table = srgb16_table();
      expand([&](std::size_t i) { return table[raw[i]]; });
      break;
    }
    case Storage::Float: {
      std::vector<float> raw(count * channels);
      fetch(OIIO::TypeDesc::FLOAT, raw.data());
      expand([&](std::size_t i) { return raw[i]; });
      break;
    }
  }
  impl_->record_peak();
  return ImageRegion(r, 3, std::move(rgb));
}

ImageRegion ImageStore::read_rgb(const std::filesystem::path& path) const {
  const ImageInfo i = info(path);
  return read_rgb(path, PixelRect{0, 0, i.width, i.height});
}

ImageRegion ImageStore::read_channel(const std::filesystem::path& path, PixelRect rect) const {
  const Impl::Layout s = impl_->layout(path);
  const PixelRect r = clip(rect, s.width, s.height);
  std::vector<float> values(static_cast<std::size_t>(r.width()) * r.height(), 0.0f);
  const OIIO::ustring name(path.string());
  if (!values.empty() && !impl_->read_pixels(name, r, 1, OIIO::TypeDesc::FLOAT, values.data())) {
    throw ImageError("image '" + path.string() + "': cannot read pixels (" + impl_->cache->geterror() + ")");
  }
  impl_->record_peak();
  return ImageRegion(r, 1, std::move(values));
}

void ImageStore::invalidate(const std::filesystem::path& path) const {
  impl_->forget_layout(path);
  impl_->cache->invalidate(OIIO::ustring(path.string()), /*force=*/true);
  impl_->strips->invalidate(path);
}

void ImageStore::use_decoded_copy(const std::filesystem::path& path, std::shared_ptr<const DecodedPhoto> copy) const {
  impl_->strips->use_copy(path, std::move(copy));
}

int ImageStore::strip_rows() const { return impl_->strip_rows; }

std::size_t ImageStore::cache_mib() const { return impl_->cache_mib; }

std::size_t ImageStore::peak_cache_bytes() const { return impl_->peak_bytes.load(); }

}  // namespace utx::scene
