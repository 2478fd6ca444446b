#include "apps/utexgen/tile_inputs_key.h"

#include <fstream>
#include <sstream>
#include <string_view>
#include <type_traits>

#include "core/atomic_file.h"
#include "core/hash.h"
#include "scene/camera_fields.h"

namespace utx::app {
namespace {

constexpr const char* kKeyFile = ".utexgen-key";

void add_number(core::Fnv1a64& h, double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  h.field(s.str());
}

void add_file_stamp(core::Fnv1a64& h, const std::filesystem::path& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  h.field(ec ? "missing" : std::to_string(size));
  const auto time = std::filesystem::last_write_time(file, ec);
  h.field(ec ? "" : std::to_string(time.time_since_epoch().count()));
}

void add_file_content(core::Fnv1a64& h, const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    h.field("missing");
    return;
  }
  std::string buffer(1 << 20, '\0');
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    h.add(std::string_view(buffer.data(), static_cast<std::size_t>(in.gcount())));
  }
}

}  // namespace

std::uint64_t scene_inputs_key(const scene::Scene& scene) {
  core::Fnv1a64 h;
  // Outputs are written in the user's frame from the local one: both go into the key (a scene
  // at origin 0 keeps the key it always had).
  if (!scene.origin.isZero(0)) {
    h.field("local origin");
    for (int i = 0; i < 3; ++i) add_number(h, scene.origin(i));
  }
  for (const auto& view : scene.views) {
    scene::for_each_camera_field(view, [&](auto value) {
      if constexpr (std::is_same_v<decltype(value), std::string_view>) h.field(value);
      else add_number(h, static_cast<double>(value));
    });
    add_file_stamp(h, view.image_path);
  }
  return h.value();
}

void add_tile_source_fields(core::Fnv1a64& h, std::uint64_t scene_key, const scene::Tile& tile) {
  h.field(core::to_hex(scene_key));
  h.field(tile.id);
  for (int i = 0; i < 3; ++i) {
    add_number(h, tile.box.min(i));
    add_number(h, tile.box.max(i));
  }
  for (const auto& camera : tile.cameras) h.field(camera);
  add_file_content(h, tile.mesh_path);
}

std::optional<std::uint64_t> TileFolderResults::stored_key(const std::string& tile) const {
  std::ifstream in(tiles_dir_ / tile / kKeyFile);
  std::string hex;
  if (!(in >> hex)) return std::nullopt;
  return core::from_hex(hex);
}

void TileFolderResults::store_key(const std::string& tile, std::uint64_t key) {
  const std::filesystem::path dir = tiles_dir_ / tile;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);  // a pipeline without Bake writes no folder
  if (ec) throw core::FileWriteError("cannot create the folder '" + dir.string() + "': " + ec.message());
  core::write_file_atomically(dir / kKeyFile, [&](std::ostream& out) { out << core::to_hex(key) << "\n"; });
}

void TileFolderResults::drop_outdated(const std::string& tile, std::optional<std::uint64_t> key) {
  const auto stored = stored_key(tile);
  if (stored && key && *stored == *key) return;
  const std::filesystem::path dir = tiles_dir_ / tile;
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  if (ec) throw core::FileWriteError("cannot remove the outdated results in '" + dir.string() + "': " + ec.message());
}

}  // namespace utx::app
