#include "apps/utexgen/tile_inputs_key.h"

#include <fstream>
#include <sstream>
#include <string_view>
#include <type_traits>

#include <nlohmann/json.hpp>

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

namespace {

// The regular files of a tile folder but the key file itself, by name (sorted: the record is the
// same whatever order the file system lists them in).
std::map<std::string, std::filesystem::path> kept_files(const std::filesystem::path& dir) {
  std::map<std::string, std::filesystem::path> files;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator(dir, ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name == kKeyFile || core::is_temporary_name(name) || !it->is_regular_file(ec)) continue;
    files[name] = it->path();
  }
  return files;
}

}  // namespace

std::optional<std::uint64_t> TileFolderResults::stored_key(const std::string& tile) const {
  const std::filesystem::path dir = tiles_dir_ / tile;
  std::ifstream in(dir / kKeyFile);
  if (!in) return std::nullopt;
  const nlohmann::json record = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  auto damaged = [&](const std::string& why) -> std::optional<std::uint64_t> {
    const std::lock_guard<std::mutex> lock(mutex_);
    damaged_[tile] = why;
    return std::nullopt;
  };
  if (!record.is_object() || !record.contains("key") || !record["key"].is_string() || !record.contains("files") ||
      !record["files"].is_object())
    return damaged((dir / kKeyFile).string() + " is not a complete record of the tile's files");
  for (const auto& [name, file] : record["files"].items()) {
    const std::filesystem::path path = dir / name;
    const std::optional<core::FileStamp> stamp = core::stamp_of_file(path);
    if (!stamp) return damaged(path.string() + " is missing");
    if (!file.is_object() || file.value("bytes", std::uint64_t{0}) != stamp->size)
      return damaged(path.string() + " is " + std::to_string(stamp->size) + " bytes, not the " +
                     std::to_string(file.is_object() ? file.value("bytes", std::uint64_t{0}) : 0) + " written");
    if (file.value("checksum", std::string()) != core::to_hex(stamp->checksum))
      return damaged(path.string() + " is not the file written (its checksum differs)");
  }
  return core::from_hex(record["key"].get<std::string>());
}

void TileFolderResults::store_key(const std::string& tile, std::uint64_t key) {
  const std::filesystem::path dir = tiles_dir_ / tile;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);  // a pipeline without Bake writes no folder
  if (ec) throw core::FileWriteError("cannot create the folder '" + dir.string() + "': " + ec.message());
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [name, path] : kept_files(dir)) {
    const std::optional<core::FileStamp> stamp = core::stamp_of_file(path);
    if (!stamp) throw core::FileWriteError("cannot read back '" + path.string() + "' to record it");
    files[name] = {{"bytes", stamp->size}, {"checksum", core::to_hex(stamp->checksum)}};
  }
  const nlohmann::json record = {{"key", core::to_hex(key)}, {"files", std::move(files)}};
  core::write_file_atomically(dir / kKeyFile, [&](std::ostream& out) { out << record.dump(1) << "\n"; });
}

std::vector<std::string> TileFolderResults::damaged() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> lines;
  for (const auto& [tile, why] : damaged_) lines.push_back("tile '" + tile + "': " + why);
  return lines;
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
