#include "scene/image_write.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <system_error>

#include <OpenImageIO/imageio.h>

#include "scene/atomic_file.h"
#include "scene/image_store.h"

namespace utx::scene {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& why) {
  throw ImageError("image '" + path.string() + "': cannot write (" + why + ")");
}

}  // namespace

void write_image(const std::filesystem::path& path, int width, int height, int channels,
                 const std::vector<float>& pixels, Encoding encoding) {
  if (width <= 0 || height <= 0 || channels <= 0) fail(path, "empty image");
  const std::size_t count = static_cast<std::size_t>(width) * height * channels;
  if (pixels.size() != count) fail(path, "pixel buffer holds " + std::to_string(pixels.size()) + " values, expected " + std::to_string(count));

  OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT;
  std::vector<std::uint8_t> bytes8;
  std::vector<std::uint16_t> bytes16;
  const void* data = pixels.data();
  if (encoding == Encoding::Srgb8 || encoding == Encoding::Srgb16) {
    const bool eight = encoding == Encoding::Srgb8;
    const float scale = eight ? 255.0f : 65535.0f;
    if (eight) bytes8.resize(count); else bytes16.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      // Alpha (last of 2 or 4 channels) is coverage, not colour: stored without the sRGB curve.
      const bool is_alpha = (channels == 2 || channels == 4) && i % channels == static_cast<std::size_t>(channels - 1);
      const float v = std::clamp(pixels[i], 0.0f, 1.0f);
      const float encoded = (is_alpha ? v : linear_to_srgb(v)) * scale + 0.5f;
      if (eight) bytes8[i] = static_cast<std::uint8_t>(encoded);
      else bytes16[i] = static_cast<std::uint16_t>(encoded);
    }
    type = eight ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
    data = eight ? static_cast<const void*>(bytes8.data()) : static_cast<const void*>(bytes16.data());
  }

  const std::filesystem::path temp = temporary_sibling(path);
  auto out = OIIO::ImageOutput::create(path.string());  // format from the target's extension
  if (!out) fail(path, "no writer for this extension: " + OIIO::geterror());
  OIIO::ImageSpec spec(width, height, channels, type);
  if (encoding != Encoding::LinearFloat) spec.attribute("oiio:ColorSpace", "sRGB");
  if (channels == 2 || channels == 4) {
    spec.alpha_channel = channels - 1;
    // Our colour is never premultiplied; without this the PNG writer divides it by alpha.
    spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  const bool ok = out->open(temp.string(), spec) && out->write_image(type, data) && out->close();
  if (!ok) {
    const std::string why = out->geterror();
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    fail(path, why);
  }
  try {
    commit_temporary(temp, path);
  } catch (const FileWriteError& e) {
    throw ImageError(e.what());
  }
}

}  // namespace utx::scene
