#pragma once
// The binary glTF container (.glb, glTF 2.0 section 4.4): a 12-byte header, the JSON chunk and
// one binary chunk, as Bake's tile files and the tileset's level contents both write it.

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace utx::nodes {

// glTF 2.0's component types, buffer-view targets and sampler codes.
namespace gltf_codes {
constexpr int kByte = 5120;
constexpr int kUnsignedByte = 5121;
constexpr int kShort = 5122;
constexpr int kUnsignedShort = 5123;
constexpr int kFloat = 5126;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kLinear = 9729;
constexpr int kLinearMipmapLinear = 9987;
constexpr int kClampToEdge = 33071;
}  // namespace gltf_codes

// Appends an accessor over a whole buffer view and returns its index.
inline int add_gltf_accessor(nlohmann::json& accessors, int view, int component, std::size_t count, const char* type) {
  accessors.push_back({{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}});
  return static_cast<int>(accessors.size()) - 1;
}

// The binary chunk, assembled one buffer view at a time.
class GlbBinaryChunk {
 public:
  // Appends bytes as a new buffer view (4-byte aligned) to `views` and returns its index;
  // `target` 0 leaves the view's target out.
  int add_view(const void* data, std::size_t size, int target, nlohmann::json& views) {
    while (bytes_.size() % 4 != 0) bytes_.push_back(0);
    nlohmann::json view = {{"buffer", 0}, {"byteOffset", bytes_.size()}, {"byteLength", size}};
    if (target != 0) view["target"] = target;
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
    views.push_back(std::move(view));
    return static_cast<int>(views.size()) - 1;
  }
  // The chunk's length must be a multiple of 4: pads it; call before the buffer's byteLength is read.
  void pad() {
    while (bytes_.size() % 4 != 0) bytes_.push_back(0);
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

// Writes the container and returns its size. Throws std::runtime_error naming `file` when it would
// exceed the format's 4 GiB, before writing anything.
inline std::uint64_t write_glb_container(std::ostream& out, std::string json_text, const GlbBinaryChunk& bin,
                                         const std::string& file) {
  while (json_text.size() % 4 != 0) json_text.push_back(' ');
  const std::uint64_t total = 12 + 8 + json_text.size() + 8 + bin.bytes().size();
  if (total > UINT32_MAX) throw std::runtime_error(file + ": exceeds the 4 GiB limit of a .glb file");
  const auto put_u32 = [&](std::uint32_t v) {
    const unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                                static_cast<unsigned char>(v >> 16), static_cast<unsigned char>(v >> 24)};
    out.write(reinterpret_cast<const char*>(b), 4);
  };
  put_u32(0x46546C67);  // "glTF"
  put_u32(2);
  put_u32(static_cast<std::uint32_t>(total));
  put_u32(static_cast<std::uint32_t>(json_text.size()));
  put_u32(0x4E4F534A);  // "JSON"
  out.write(json_text.data(), static_cast<std::streamsize>(json_text.size()));
  put_u32(static_cast<std::uint32_t>(bin.bytes().size()));
  put_u32(0x004E4942);  // "BIN\0"
  out.write(reinterpret_cast<const char*>(bin.bytes().data()), static_cast<std::streamsize>(bin.bytes().size()));
  return total;
}

}  // namespace utx::nodes
