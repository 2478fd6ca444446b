#include "scene/strip_cache.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <list>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "scene/decoded_photo.h"
#include "scene/jpeg_rows.h"

namespace utx::scene {

struct StripCache::Impl {
  struct File;
  struct Strip {
    std::unique_ptr<std::uint8_t[]> samples;
    std::size_t bytes = 0;
    File* file = nullptr;
    int index = 0;
    std::list<Strip*>::iterator recency;  // valid while the strip is cached
  };
  struct File {
    std::filesystem::path path;
    Geometry geometry;
    std::mutex decode_mutex;                     // held while `input` is used
    // Sequential JPEGs are decoded by JpegRows (rows above skipped, not decoded), the rest by
    // OpenImageIO; which one is found at the first decode. Guarded by decode_mutex.
    enum class Decoder { Unknown, Jpeg, Oiio } decoder = Decoder::Unknown;
    std::unique_ptr<JpegRows> jpeg;              // guarded by decode_mutex
    std::unique_ptr<OIIO::ImageInput> input;     // guarded by decode_mutex
    std::string broken;                          // why decoding failed; guarded by decode_mutex
    std::vector<std::shared_ptr<Strip>> strips;  // guarded by Impl::mutex
    std::shared_ptr<const DecodedPhoto> copy;    // read instead of decoding; guarded by Impl::mutex
    bool open = false;                           // in open_files; guarded by Impl::mutex
    std::list<File*>::iterator open_position;
  };

  std::size_t cap_bytes = 0;
  int strip_rows = 0;
  std::size_t max_open_files = 0;

  mutable std::mutex mutex;
  std::unordered_map<std::string, std::unique_ptr<File>> files;
  std::list<Strip*> recency;    // front: most recently used
  std::list<File*> open_files;  // front: most recently opened
  std::size_t bytes = 0;

  int rows_per_strip(const Geometry& g) const { return strip_rows > 0 ? strip_rows : std::max(1, g.height); }
  std::size_t row_bytes(const Geometry& g) const {
    return static_cast<std::size_t>(g.width) * g.channels * g.sample_bytes;
  }

  // Under `mutex`.
  void drop_strips(File& f) {
    for (auto& strip : f.strips)
      if (strip) {
        recency.erase(strip->recency);
        bytes -= strip->bytes;
        strip.reset();
      }
  }

  // Under `mutex`.
  File& entry(const std::filesystem::path& path) {
    auto& slot = files[path.string()];
    if (!slot) {
      slot = std::make_unique<File>();
      slot->path = path;
    }
    return *slot;
  }

  File& file_for(const std::filesystem::path& path, const Geometry& g) {
    std::lock_guard lock(mutex);
    File& f = entry(path);
    const bool same = f.geometry.width == g.width && f.geometry.height == g.height &&
                      f.geometry.channels == g.channels && f.geometry.sample_bytes == g.sample_bytes;
    if (!same) {  // first use, or the file was rewritten with another shape
      drop_strips(f);
      f.geometry = g;
      const int rows = rows_per_strip(g);
      f.strips.assign(static_cast<std::size_t>((g.height + rows - 1) / rows), nullptr);
    }
    return f;
  }

  // Holds the cached strips among [s0, s1] in `held` (index s - s0); true when one is missing.
  bool take_cached(File& f, int s0, int s1, std::vector<std::shared_ptr<const Strip>>& held) {
    std::lock_guard lock(mutex);
    bool missing = false;
    for (int s = s0; s <= s1; ++s) {
      auto& slot = held[static_cast<std::size_t>(s - s0)];
      if (slot) continue;
      if (static_cast<std::size_t>(s) >= f.strips.size()) {  // the file changed shape meanwhile
        missing = true;
        continue;
      }
      const std::shared_ptr<Strip>& cached = f.strips[static_cast<std::size_t>(s)];
      if (!cached) {
        missing = true;
        continue;
      }
      recency.splice(recency.begin(), recency, cached->recency);
      slot = cached;
    }
    return missing;
  }

  void insert(File& f, const std::shared_ptr<Strip>& strip) {
    std::lock_guard lock(mutex);
    if (static_cast<std::size_t>(strip->index) >= f.strips.size()) return;  // the file changed shape
    auto& slot = f.strips[static_cast<std::size_t>(strip->index)];
    if (slot) return;  // invalidated and decoded again meanwhile
    slot = strip;
    recency.push_front(strip.get());
    strip->recency = recency.begin();
    bytes += strip->bytes;
    while (bytes > cap_bytes && recency.size() > 1) {
      Strip* victim = recency.back();
      recency.pop_back();
      bytes -= victim->bytes;
      victim->file->strips[static_cast<std::size_t>(victim->index)].reset();  // readers keep theirs
    }
  }

  // With f.decode_mutex held. Closes the decoders of the least recently opened other files beyond
  // the limit (skipping any another thread is using).
  void note_open(File& f) {
    std::lock_guard lock(mutex);
    if (f.open) open_files.erase(f.open_position);
    open_files.push_front(&f);
    f.open_position = open_files.begin();
    f.open = true;
    for (auto it = std::prev(open_files.end()); open_files.size() > max_open_files && it != open_files.begin();) {
      File* other = *it;
      auto before = std::prev(it);
      std::unique_lock other_lock(other->decode_mutex, std::try_to_lock);
      if (other_lock.owns_lock()) {
        other->input.reset();
        other->jpeg.reset();
        other->open = false;
        open_files.erase(it);
      }
      it = before;
    }
  }

  void note_closed(File& f) {
    std::lock_guard lock(mutex);
    if (f.open) open_files.erase(f.open_position);
    f.open = false;
  }

  // Strip s of f with room for `rows` rows, not yet filled.
  std::shared_ptr<Strip> new_strip(File& f, const Geometry& g, int s, int rows) const {
    auto strip = std::make_shared<Strip>();
    strip->bytes = row_bytes(g) * static_cast<std::size_t>(rows);
    strip->samples = std::make_unique_for_overwrite<std::uint8_t[]>(strip->bytes);
    strip->file = &f;
    strip->index = s;
    return strip;
  }

  // Reads the strips missing from `held` from the file's decoded copy, if it has one of its shape;
  // true when some are still missing. A copy that fails a read is dropped and removed (a later run
  // writes it again), and this read goes on from the photo itself.
  bool fill_from_copy(File& f, int s0, int s1, std::vector<std::shared_ptr<const Strip>>& held) {
    std::shared_ptr<const DecodedPhoto> copy;
    Geometry g;
    {
      std::lock_guard lock(mutex);
      copy = f.copy;
      g = f.geometry;
    }
    if (!copy) return true;
    const DecodedPhoto::Geometry& c = copy->geometry();
    if (c.width != g.width || c.height != g.height || c.channels != g.channels || c.sample_bytes != g.sample_bytes)
      return true;
    const int rows = rows_per_strip(g);
    try {
      for (int s = s0; s <= s1; ++s) {
        auto& slot = held[static_cast<std::size_t>(s - s0)];
        if (slot) continue;
        const int y0 = s * rows, y1 = std::min(g.height, y0 + rows);
        auto strip = new_strip(f, g, s, y1 - y0);
        copy->read_rows(y0, y1, strip->samples.get());
        insert(f, strip);
        slot = std::move(strip);
      }
      return false;
    } catch (const DecodedPhotoError&) {
      {
        std::lock_guard lock(mutex);
        if (f.copy == copy) f.copy.reset();
      }
      std::error_code ignored;
      std::filesystem::remove(copy->path(), ignored);
      return true;
    }
  }

  // With f.decode_mutex held.
  std::shared_ptr<Strip> decode(File& f, int s) {
    const Geometry& g = f.geometry;
    const int rows = rows_per_strip(g);
    const int y0 = s * rows, y1 = std::min(g.height, y0 + rows);
    // A photo that failed once fails every later read, wherever its strips were: rows the decoder
    // could not produce are filled with grey, not known to be missing.
    auto fail_with = [&](std::string message) -> ImageError {
      f.input.reset();
      f.jpeg.reset();
      note_closed(f);
      {
        std::lock_guard lock(mutex);
        drop_strips(f);
      }
      f.broken = std::move(message);
      return ImageError(f.broken);
    };
    auto fail = [&](const std::string& why) -> ImageError {
      return fail_with("image '" + f.path.string() + "': cannot read pixels (" + why + ")");
    };
    if (y0 >= g.height) throw fail("the file changed while it was being read");
    if (f.decoder == File::Decoder::Unknown) {
      f.jpeg = JpegRows::open(f.path);
      f.decoder = f.jpeg ? File::Decoder::Jpeg : File::Decoder::Oiio;
      if (f.jpeg) note_open(f);
    }
    if (f.decoder == File::Decoder::Jpeg) {
      auto same_shape = [&](const JpegRows& j) {
        return j.width() == g.width && j.height() == g.height && j.channels() == g.channels && g.sample_bytes == 1;
      };
      if (f.jpeg && !same_shape(*f.jpeg)) f.jpeg.reset();  // opened before the file was rewritten
      if (!f.jpeg) {
        f.jpeg = JpegRows::open(f.path);
        if (!f.jpeg) throw fail("the file changed while it was being read");
        note_open(f);
        if (!same_shape(*f.jpeg)) throw fail("the file changed while it was being read");
      }
      auto strip = new_strip(f, g, s, y1 - y0);
      try {
        f.jpeg->read(y0, y1, strip->samples.get());
      } catch (const JpegRowsError& e) {
        throw fail_with(e.what());
      }
      if (y1 == g.height) {  // any later read starts again from the top
        f.jpeg.reset();
        note_closed(f);
      }
      return strip;
    }
    auto matches = [&](const OIIO::ImageSpec& spec) {
      return spec.width == g.width && spec.height == g.height && spec.nchannels == g.channels &&
             static_cast<int>(spec.format.size()) == g.sample_bytes;
    };
    if (f.input && !matches(f.input->spec())) f.input.reset();  // opened before the file was rewritten
    if (!f.input) {
      // PNG/TIFF alpha would otherwise be premultiplied into the colour.
      OIIO::ImageSpec config;
      config.attribute("oiio:UnassociatedAlpha", 1);
      f.input = OIIO::ImageInput::open(f.path.string(), &config);
      if (!f.input) throw fail(OIIO::geterror());
      note_open(f);
      if (!matches(f.input->spec())) throw fail("the file changed while it was being read");
    }
    const OIIO::ImageSpec& spec = f.input->spec();
    auto strip = new_strip(f, g, s, y1 - y0);
    // Native samples straight into the strip: no staging buffer, no conversion. A row above the
    // decoder's position makes the reader reopen the file (baseline JPEG decodes from the top).
    // libjpeg reports a truncated or corrupt file as a warning and returns grey rows: OIIO then
    // succeeds but keeps the message, which is taken as the failure it is.
    const bool ok = f.input->read_native_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, strip->samples.get());
    if (!ok || f.input->has_error()) {
      const std::string why = f.input->geterror();
      throw fail(why.empty() ? "decoding failed" : why);
    }
    if (y1 == g.height) {  // any later read starts again from the top
      f.input.reset();
      note_closed(f);
    }
    return strip;
  }
};

StripCache::StripCache(std::size_t cap_bytes, int strip_rows, std::size_t max_open_files)
    : impl_(std::make_unique<Impl>()) {
  impl_->cap_bytes = cap_bytes;
  impl_->strip_rows = std::max(0, strip_rows);
  impl_->max_open_files = std::max<std::size_t>(1, max_open_files);
}

StripCache::~StripCache() = default;

void StripCache::read(const std::filesystem::path& path, const Geometry& geometry, const PixelRect& rect, int channels,
                      void* out) const {
  if (rect.empty()) return;
  Impl::File& f = impl_->file_for(path, geometry);
  const int rows = impl_->rows_per_strip(geometry);
  const int s0 = rect.y0 / rows, s1 = (rect.y1 - 1) / rows;
  std::vector<std::shared_ptr<const Impl::Strip>> held(static_cast<std::size_t>(s1 - s0 + 1));
  if (impl_->take_cached(f, s0, s1, held) && impl_->fill_from_copy(f, s0, s1, held)) {
    std::lock_guard decoding(f.decode_mutex);
    if (!f.broken.empty()) throw ImageError(f.broken);
    impl_->take_cached(f, s0, s1, held);  // another reader may have decoded some meanwhile
    for (int s = s0; s <= s1; ++s) {      // ascending: the decoder runs forward
      auto& slot = held[static_cast<std::size_t>(s - s0)];
      if (slot) continue;
      std::shared_ptr<Impl::Strip> strip = impl_->decode(f, s);
      impl_->insert(f, strip);
      slot = std::move(strip);
    }
  }

  const std::size_t sample_bytes = static_cast<std::size_t>(geometry.sample_bytes);
  const std::size_t pixel_in = static_cast<std::size_t>(geometry.channels) * sample_bytes;
  const std::size_t pixel_out = static_cast<std::size_t>(channels) * sample_bytes;
  const std::size_t row_in = impl_->row_bytes(geometry);
  for (int s = s0; s <= s1; ++s) {
    const std::size_t rows_in_strip = static_cast<std::size_t>(std::min(geometry.height, (s + 1) * rows) - s * rows);
    if (held[static_cast<std::size_t>(s - s0)]->bytes != rows_in_strip * row_in)
      throw ImageError("image '" + path.string() + "': cannot read pixels (the file changed while it was being read)");
  }
  auto* dst = static_cast<std::uint8_t*>(out);
  for (int y = rect.y0; y < rect.y1; ++y) {
    const Impl::Strip& strip = *held[static_cast<std::size_t>(y / rows - s0)];
    const std::uint8_t* src = strip.samples.get() + static_cast<std::size_t>(y % rows) * row_in +
                              static_cast<std::size_t>(rect.x0) * pixel_in;
    if (pixel_in == pixel_out) {
      std::memcpy(dst, src, static_cast<std::size_t>(rect.width()) * pixel_out);
      dst += static_cast<std::size_t>(rect.width()) * pixel_out;
      continue;
    }
    for (int x = rect.x0; x < rect.x1; ++x, src += pixel_in, dst += pixel_out) std::memcpy(dst, src, pixel_out);
  }
}

void StripCache::invalidate(const std::filesystem::path& path) const {
  Impl::File* f = nullptr;
  {
    std::lock_guard lock(impl_->mutex);
    const auto it = impl_->files.find(path.string());
    if (it == impl_->files.end()) return;
    f = it->second.get();
    impl_->drop_strips(*f);
    f->copy.reset();  // made from the file as it was
  }
  std::lock_guard decoding(f->decode_mutex);
  f->broken.clear();
  f->input.reset();
  f->jpeg.reset();
  f->decoder = Impl::File::Decoder::Unknown;
  impl_->note_closed(*f);
}

void StripCache::use_copy(const std::filesystem::path& path, std::shared_ptr<const DecodedPhoto> copy) const {
  std::lock_guard lock(impl_->mutex);
  impl_->entry(path).copy = std::move(copy);
}

std::size_t StripCache::bytes_in_use() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->bytes;
}

}  // namespace utx::scene
