#include "scene/index/scene_fingerprint.h"

#include <bit>
#include <filesystem>

#include "scene/camera_fields.h"

namespace utx::scene {

Fingerprint& Fingerprint::add(std::string_view bytes) {
  constexpr unsigned char kSeparator = 0xff;
  hash_.add(bytes).add_bytes(&kSeparator, 1);
  return *this;
}

Fingerprint& Fingerprint::add(double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  return add(std::string_view(reinterpret_cast<const char*>(&bits), sizeof bits));
}

Fingerprint& Fingerprint::add(std::int64_t value) {
  return add(std::string_view(reinterpret_cast<const char*>(&value), sizeof value));
}

void add_cameras(Fingerprint& fp, const Scene& scene) {
  fp.add(static_cast<std::int64_t>(scene.views.size()));
  for (const View& view : scene.views) for_each_camera_field(view, [&](auto value) { fp.add(value); });
}

void add_tile_meshes(Fingerprint& fp, const Scene& scene) {
  // The products are in the local frame; a scene at origin 0 keeps the fingerprint it always had.
  if (!scene.origin.isZero(0)) fp.add("local origin").add(scene.origin.x()).add(scene.origin.y()).add(scene.origin.z());
  fp.add(static_cast<std::int64_t>(scene.tiles.size()));
  for (const Tile& tile : scene.tiles) {
    fp.add(tile.id).add(tile.mesh_path.string());
    for (int a = 0; a < 3; ++a) fp.add(tile.box.min[a]).add(tile.box.max[a]);
    std::error_code ec;
    const auto size = std::filesystem::file_size(tile.mesh_path, ec);
    if (ec) throw SceneError(tile.mesh_path.string() + ": tile '" + tile.id + "': cannot read mesh file: " + ec.message());
    const auto mtime = std::filesystem::last_write_time(tile.mesh_path, ec);
    if (ec) throw SceneError(tile.mesh_path.string() + ": tile '" + tile.id + "': cannot stat mesh file: " + ec.message());
    fp.add(static_cast<std::int64_t>(size)).add(static_cast<std::int64_t>(mtime.time_since_epoch().count()));
  }
}

}  // namespace utx::scene
