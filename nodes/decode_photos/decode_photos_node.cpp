// DecodePhotos: decodes the photos that cannot be read by rows once per run into OUT/global/photos
// (strips with a checksum each, scene/decoded_photo.h) and hands the tiles a scene whose image
// store reads those instead of decoding the PNG again. Without a copy, each tile that needs a
// window near the bottom of a PNG decodes it from its top, once per tile, and again whenever the
// strips were evicted. Sequential JPEGs need none under `compressed_strips`: the store skips to
// the rows a window needs (scene/jpeg_rows.h). Copies stay valid across runs while their photos
// are unchanged.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include <tbb/parallel_for.h>

#include "core/atomic_file.h"
#include "core/hash.h"
#include "graph/param_table.h"
#include "graph/registry.h"
#include "nodes/common/ports/decode_photos.h"
#include "nodes/common/run_inputs.h"
#include "nodes/decode_photos/register.h"
#include "scene/decoded_photo.h"
#include "scene/image_store.h"
#include "scene/jpeg_rows.h"

namespace utx::nodes {
namespace {

constexpr int kVersion = 2;
constexpr const char* kCopyExtension = ".strips";
constexpr const char* kFormerCopyExtension = ".rows";  // raw_rows' copies before version 2: removed
// Photos per hand-out: small enough that the ranks of a distributed run share the work evenly,
// large enough that every core of a rank has photos to decode.
constexpr std::size_t kPhotosPerBatch = 16;

struct DecodePhotosOptions {
  double keep_free_gib = 2.0;
};

const graph::ParamTable<DecodePhotosOptions>& decode_photos_params() {
  static const auto table = graph::ParamTable<DecodePhotosOptions>()
                                .real("keep_free_gib", &DecodePhotosOptions::keep_free_gib, 0.0, 1e6,
                                      "disk space left free in OUT: a photo whose copy would leave less is read "
                                      "from the photo file itself")
                                .not_affecting_result();
  return table;
}

// <file name>.<8 hex digits of the absolute path>.strips: readable, two photos of one name in
// different folders do not meet, and a scene given by a relative path finds the copies a run
// given the absolute one made.
std::string copy_name(const std::filesystem::path& photo) {
  core::Fnv1a64 h;
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(photo, ec);
  h.field((ec ? photo : absolute).lexically_normal().string());
  return photo.filename().string() + "." + core::to_hex(h.value()).substr(0, 8) + kCopyExtension;
}

// What an impl copies, and how.
struct CopyPolicy {
  scene::DecodedPhoto::Codec codec = scene::DecodedPhoto::Codec::Deflate;
  bool copy_row_jpegs = false;  // false: JPEGs that scene::JpegRows reads get no copy
};

class DecodePhotosNode : public graph::Node {
 public:
  DecodePhotosNode(const DecodePhotosOptions& options, CopyPolicy policy)
      : keep_free_bytes_(static_cast<std::uint64_t>(options.keep_free_gib * 1073741824.0)), policy_(policy) {}

  void process(graph::NodeContext& ctx) const override {
    const auto start = std::chrono::steady_clock::now();
    const SceneContext& sc = ctx.in(ports::decode_photos::kSceneIn);
    if (!sc.images) {  // nothing reads photos through a store here
      ctx.out(ports::decode_photos::kScene, sc);
      return;
    }
    std::vector<std::filesystem::path> photos;
    std::set<std::string> seen;
    for (const scene::View& view : sc.scene->views)
      if (seen.insert(view.image_path.string()).second) photos.push_back(view.image_path);
    const std::filesystem::path dir = sc.global_dir / "photos";
    std::filesystem::create_directories(dir);
    std::vector<std::filesystem::path> copies;
    for (const auto& photo : photos) copies.push_back(dir / copy_name(photo));
    const int strip_rows = sc.images->strip_rows();
    // The copies found in order or written here, each photo's in its own slot.
    std::vector<std::optional<scene::DecodedPhoto>> held(photos.size());
    // Photos read straight from the file (sequential JPEGs under compressed_strips): no copy.
    std::vector<char> direct(photos.size(), 0);

    std::atomic<std::size_t> written{0}, not_strip{0}, left_for_space{0};
    std::mutex warnings_mutex;
    std::vector<std::string> warnings;
    const auto note = [&](std::string message) {
      std::lock_guard lock(warnings_mutex);
      warnings.push_back(std::move(message));
    };
    const std::size_t batches = (photos.size() + kPhotosPerBatch - 1) / kPhotosPerBatch;
    ctx.share().split(ctx.node_name(), batches, [&](std::size_t b) {
      const std::size_t first = b * kPhotosPerBatch, last = std::min(photos.size(), first + kPhotosPerBatch);
      tbb::parallel_for(first, last, [&](std::size_t p) {
        ctx.check_cancelled();
        std::string why;
        // Texturing reads the colour only: a photo's alpha (a mask, a cut-out) is not honoured,
        // and saying so is better than a mask silently ignored.
        const auto note_alpha = [&] {
          const int channels = held[p]->geometry().channels;
          if (channels == 2 || channels == 4)
            note("image '" + photos[p].string() + "' has an alpha channel, which utexgen ignores: every pixel is "
                 "textured as photographed (remove masked photos or mask by other means)");
        };
        if (!policy_.copy_row_jpegs && scene::JpegRows::open(photos[p])) {
          direct[p] = 1;
          return;
        }
        held[p] = scene::DecodedPhoto::open(copies[p], photos[p], &why);
        if (held[p] && held[p]->codec() != policy_.codec) held[p].reset();  // made by the other impl
        if (held[p]) return note_alpha();
        if (!why.empty()) note(why + "; decoding the photo again");
        // A photo that cannot be decoded is left to the tiles, which report it as they always did.
        try {
          auto made = scene::DecodedPhoto::write(photos[p], copies[p], strip_rows, keep_free_bytes_, policy_.codec);
          if (auto* copy = std::get_if<scene::DecodedPhoto>(&made)) {
            held[p] = std::move(*copy);
            ++written;
            note_alpha();
          } else if (std::get<scene::DecodedPhoto::NoCopy>(made) == scene::DecodedPhoto::NoCopy::NoRoom) {
            ++left_for_space;
          } else {
            ++not_strip;
          }
        } catch (const scene::DecodedPhotoError& e) {
          note(std::string(e.what()) + "; no decoded copy");
        } catch (const core::FileWriteError& e) {
          note(std::string(e.what()) + "; the photo is read from its file");
        }
      });
    });
    std::sort(warnings.begin(), warnings.end());  // the same run.json whatever the threads' order
    for (auto& w : warnings) ctx.warn(std::move(w));
    if (left_for_space > 0)
      ctx.warn(std::to_string(left_for_space.load()) + " photos got no decoded copy: " + dir.string() +
               " would have had less than keep_free_gib free; they are decoded where tiles read them");

    // Every rank takes every copy that is in order, whichever rank wrote it: those of the batches
    // other ranks took are opened here.
    std::size_t used = 0, read_direct = 0;
    std::uint64_t bytes = 0;
    std::set<std::string> expected;
    for (std::size_t p = 0; p < photos.size(); ++p) {
      // Another rank's photo: whether it is read direct is asked again (a header read).
      if (!held[p] && !direct[p] && !policy_.copy_row_jpegs && scene::JpegRows::open(photos[p])) direct[p] = 1;
      if (direct[p]) {
        ++read_direct;
        continue;
      }
      expected.insert(copies[p].filename().string());
      std::string why;
      if (!held[p]) held[p] = scene::DecodedPhoto::open(copies[p], photos[p], &why);
      if (held[p] && held[p]->codec() != policy_.codec) held[p].reset();
      if (!held[p]) continue;
      bytes += held[p]->file_bytes();
      ++used;
      sc.images->use_decoded_copy(photos[p], std::make_shared<const scene::DecodedPhoto>(std::move(*held[p])));
    }
    // Copies of photos the scene no longer has, and temporaries of a killed run, go. Rank 0 holds
    // the output folder's lock, so no other process is writing here.
    ctx.share().on_first_rank(ctx.node_name() + " (clean-up)", [&] {
      std::error_code ec;
      for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        const bool stale_copy =
            (name.ends_with(kCopyExtension) && !expected.contains(name)) || name.ends_with(kFormerCopyExtension);
        if (stale_copy || core::is_temporary_name(name)) std::filesystem::remove(entry.path(), ec);
      }
    });

    ctx.stat("recomputed", written > 0 ? 1.0 : 0.0);
    ctx.stat("photos", static_cast<double>(photos.size()));
    ctx.stat("decoded", static_cast<double>(written.load()));
    ctx.stat("copies_used", static_cast<double>(used));
    ctx.stat("read_from_jpeg", static_cast<double>(read_direct));
    ctx.stat("not_strip_photos", static_cast<double>(not_strip.load()));
    ctx.stat("left_for_space", static_cast<double>(left_for_space.load()));
    ctx.stat("copy_bytes", static_cast<double>(bytes));
    ctx.stat("seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    ctx.out(ports::decode_photos::kScene, sc);
  }

 private:
  std::uint64_t keep_free_bytes_;
  CopyPolicy policy_;
};

}  // namespace

void register_decode_photos(graph::Registry& registry) {
  graph::NodeType t;
  t.type = "DecodePhotos";
  t.doc = "Once per run: decodes every photo once, so that the tiles read windows of them without decoding "
          "them again; its scene output is the input scene with that store of decoded photos.";
  t.scope = graph::Scope::Global;
  t.inputs = {ports::decode_photos::kSceneIn.spec()};
  t.outputs = {ports::decode_photos::kScene.spec()};
  registry.add_type(std::move(t));

  // The two impls differ only in what they copy and how.
  const auto add_impl = [&registry](std::string name, CopyPolicy policy, bool default_impl, std::string doc) {
    graph::NodeImpl d;
    d.type = "DecodePhotos";
    d.impl = std::move(name);
    d.version = kVersion;
    d.default_impl = default_impl;
    d.doc = std::move(doc);
    d.params = decode_photos_params().specs();
    d.concurrency = 1;
    d.create = [policy](const graph::Params& p) {
      return std::make_unique<DecodePhotosNode>(decode_photos_params().read(p), policy);
    };
    registry.add_impl(std::move(d));
  };
  add_impl("compressed_strips", CopyPolicy{}, false,
           "Sequential JPEG photos get no copy: the image store decodes the rows a window needs straight from the "
           "JPEG, skipping the rows above it without their inverse DCT. Every other PNG, scanline TIFF or "
           "progressive JPEG photo gets global_dir/photos/<photo>.<path hash>.strips: its native samples in "
           "strips, each stored as differences from the pixel to the left and deflated (about the size of a PNG), "
           "with a checksum per strip that is checked on every read (a copy that fails is removed and the photo "
           "decoded instead). Copies are reused while the photo's size and modification time are unchanged; those "
           "of photos no longer in the scene, or read straight from the JPEG, are removed. Split over the ranks of "
           "a distributed run.");
  // The default while reading windows straight from a 12 MP JPEG costs the tiles more than twice
  // their time (docs/results.md, "Photo store"): disk is cheaper than a city's hours.
  add_impl("raw_rows", CopyPolicy{scene::DecodedPhoto::Codec::Raw, /*copy_row_jpegs=*/true}, true,
           "Writes global_dir/photos/<photo>.<path hash>.strips for every JPEG, PNG or scanline TIFF photo: its "
           "native samples row by row, uncompressed (width x height x channels bytes, twice that for 16-bit: "
           "several times the photos' size), with a checksum per strip that is checked on every read. The fastest "
           "reads, for scenes whose photos' decoded size fits the disk easily; otherwise as compressed_strips.");
}

}  // namespace utx::nodes
