#include "scene/index/scene_fingerprint.h"

#include <bit>
#include <cstdio>
#include <filesystem>

namespace utx::scene {

Fingerprint& Fingerprint::add(std::string_view bytes) {
  for (unsigned char c : bytes) {
    state_ ^= c;
    state_ *= 1099511628211ull;
  }
  // A separator, so ("ab", "c") and ("a", "bc") differ.
  state_ ^= 0xff;
  state_ *= 1099511628211ull;
  return *this;
}

Fingerprint& Fingerprint::add(double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  return add(std::string_view(reinterpret_cast<const char*>(&bits), sizeof bits));
}

Fingerprint& Fingerprint::add(std::int64_t value) {
  return add(std::string_view(reinterpret_cast<const char*>(&value), sizeof value));
}

std::string Fingerprint::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(state_));
  return buf;
}

void add_cameras(Fingerprint& fp, const Scene& scene) {
  fp.add(static_cast<std::int64_t>(scene.views.size()));
  for (const View& view : scene.views) {
    const Intrinsics& in = view.camera.intrinsics();
    fp.add(view.name).add(std::string_view(to_string(in.model)));
    fp.add(static_cast<std::int64_t>(in.width)).add(static_cast<std::int64_t>(in.height));
    for (double v : {in.fx, in.fy, in.cx, in.cy, in.k1, in.k2, in.p1, in.p2}) fp.add(v);
    for (int i = 0; i < 9; ++i) fp.add(view.camera.rotation()(i / 3, i % 3));
    for (int i = 0; i < 3; ++i) fp.add(view.camera.translation()[i]);
  }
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
