#include "scene/jpeg_rows.h"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>

#include <jpeglib.h>  // after <cstdio>: it uses FILE and size_t without including them

namespace utx::scene {
namespace jpeg_rows_detail {  // named: JpegRows::Decoder holds one

// libjpeg reports a fatal error through error_exit, which must not return: it jumps back to the
// setjmp of the call that was under way (a C++ exception must not unwind through libjpeg's C
// frames). Warnings (corrupt data, a truncated file: libjpeg then fills grey) are kept and taken
// as failures, as OpenImageIO's reader takes them.
struct ErrorTrap {
  jpeg_error_mgr manager{};  // first: libjpeg's j_common_ptr->err points here
  std::jmp_buf jump{};
  char message[JMSG_LENGTH_MAX] = {};
  bool failed = false;
};

}  // namespace jpeg_rows_detail
namespace {
using jpeg_rows_detail::ErrorTrap;

extern "C" void trap_error_exit(j_common_ptr info) {
  auto* trap = reinterpret_cast<ErrorTrap*>(info->err);
  (*info->err->format_message)(info, trap->message);
  trap->failed = true;
  std::longjmp(trap->jump, 1);
}

extern "C" void trap_emit_message(j_common_ptr info, int level) {
  auto* trap = reinterpret_cast<ErrorTrap*>(info->err);
  if (level >= 0 || trap->failed) return;  // trace messages, or a warning already kept
  (*info->err->format_message)(info, trap->message);
  trap->failed = true;
}

}  // namespace

struct JpegRows::Decoder {
  std::filesystem::path photo;
  std::FILE* file = nullptr;
  ErrorTrap trap;
  jpeg_decompress_struct info{};
  bool created = false;
  bool started = false;  // jpeg_start_decompress done: output_scanline is the next row
  int width = 0, height = 0, channels = 0;

  ~Decoder() {
    if (created) jpeg_destroy_decompress(&info);
    if (file) std::fclose(file);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw JpegRowsError("image '" + photo.string() + "': cannot read pixels (" + what + ")");
  }

  // Runs `step` (libjpeg calls on POD state only: a longjmp skips destructors) under the trap;
  // false when libjpeg failed or warned.
  template <typename Step>
  bool trapped(Step&& step) {
    if (setjmp(trap.jump) != 0) return false;
    step();
    return !trap.failed;
  }

  // From the file's top to the first row: header read, output set as OpenImageIO sets it.
  bool begin() {
    std::rewind(file);
    if (created) jpeg_abort_decompress(&info);
    started = false;
    trap.failed = false;
    return trapped([this] {
      if (!created) {
        jpeg_create_decompress(&info);
        created = true;
      }
      jpeg_stdio_src(&info, file);
      jpeg_read_header(&info, TRUE);
    });
  }

  bool start() {
    return trapped([this] {
      info.out_color_space = info.num_components == 1 ? JCS_GRAYSCALE : JCS_RGB;
      jpeg_start_decompress(&info);
      started = true;
    });
  }
};

JpegRows::JpegRows(std::unique_ptr<Decoder> decoder) : decoder_(std::move(decoder)) {}
JpegRows::~JpegRows() = default;

std::unique_ptr<JpegRows> JpegRows::open(const std::filesystem::path& photo) {
  auto d = std::make_unique<Decoder>();
  d->photo = photo;
  d->file = std::fopen(photo.c_str(), "rbe");
  if (!d->file) return nullptr;
  unsigned char soi[2] = {0, 0};
  if (std::fread(soi, 1, 2, d->file) != 2 || soi[0] != 0xFF || soi[1] != 0xD8) return nullptr;
  d->info.err = jpeg_std_error(&d->trap.manager);
  d->trap.manager.error_exit = trap_error_exit;
  d->trap.manager.emit_message = trap_emit_message;
  if (!d->begin()) return nullptr;
  const jpeg_decompress_struct& i = d->info;
  const bool grey = i.num_components == 1 && i.jpeg_color_space == JCS_GRAYSCALE;
  const bool colour = i.num_components == 3 && (i.jpeg_color_space == JCS_YCbCr || i.jpeg_color_space == JCS_RGB);
  if (i.progressive_mode || i.data_precision != 8 || !(grey || colour)) return nullptr;
  d->width = static_cast<int>(i.image_width);
  d->height = static_cast<int>(i.image_height);
  d->channels = grey ? 1 : 3;
  if (d->width <= 0 || d->height <= 0) return nullptr;
  return std::unique_ptr<JpegRows>(new JpegRows(std::move(d)));
}

int JpegRows::width() const { return decoder_->width; }
int JpegRows::height() const { return decoder_->height; }
int JpegRows::channels() const { return decoder_->channels; }

void JpegRows::read(int y0, int y1, std::uint8_t* out) {
  Decoder& d = *decoder_;
  if (y0 < 0 || y1 > d.height || y0 >= y1)
    d.fail("rows " + std::to_string(y0) + ".." + std::to_string(y1) + " asked of " + std::to_string(d.height));
  const auto why = [&d] { return std::string(d.trap.message[0] != '\0' ? d.trap.message : "decoding failed"); };
  if (d.trap.failed || !d.started || static_cast<int>(d.info.output_scanline) > y0) {
    if (!d.begin() || !d.start()) d.fail(why());
  }
  const std::size_t row = row_bytes();
  const bool ok = d.trapped([&d, y0, y1, out, row] {
    const JDIMENSION above = static_cast<JDIMENSION>(y0) - d.info.output_scanline;
    if (above > 0) jpeg_skip_scanlines(&d.info, above);
    JSAMPROW rows[16];
    while (d.info.output_scanline < static_cast<JDIMENSION>(y1)) {
      const JDIMENSION next = d.info.output_scanline;
      const JDIMENSION want = std::min<JDIMENSION>(16, static_cast<JDIMENSION>(y1) - next);
      for (JDIMENSION k = 0; k < want; ++k) rows[k] = out + static_cast<std::size_t>(next + k - y0) * row;
      if (jpeg_read_scanlines(&d.info, rows, want) == 0) {  // a suspending source only; stdio never suspends
        std::strcpy(d.trap.message, "the decoder stopped");
        d.trap.failed = true;
        return;
      }
    }
  });
  if (!ok) {
    const std::string reason = why();
    d.started = false;  // the next read starts again (and fails again for a broken file)
    d.fail(reason);
  }
}

}  // namespace utx::scene
