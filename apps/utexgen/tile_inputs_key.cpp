#include "apps/utexgen/tile_inputs_key.h"

#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "graph/cache_key.h"

namespace utx::app {
namespace {

constexpr const char* kKeyFile = ".utexgen-key";

void add_number(graph::Fnv1a64& h, double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  h.field(s.str());
}

void add_file_stamp(graph::Fnv1a64& h, const std::filesystem::path& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  h.field(ec ? "missing" : std::to_string(size));
  const auto time = std::filesystem::last_write_time(file, ec);
  h.field(ec ? "" : std::to_string(time.time_since_epoch().count()));
}

void add_file_content(graph::Fnv1a64& h, const std::filesystem::path& file) {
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
  graph::Fnv1a64 h;
  for (const auto& view : scene.views) {
    h.field(view.name);
    const auto& c = view.camera;
    const auto& k = c.intrinsics();
    h.field(scene::to_string(k.model));
    for (double v : {double(k.width), double(k.height), k.fx, k.fy, k.cx, k.cy, k.k1, k.k2, k.p1, k.p2}) add_number(h, v);
    for (int i = 0; i < 9; ++i) add_number(h, c.rotation()(i / 3, i % 3));
    for (int i = 0; i < 3; ++i) add_number(h, c.translation()(i));
    add_file_stamp(h, view.image_path);
  }
  return h.value();
}

std::uint64_t tile_inputs_key(std::uint64_t pipeline_fingerprint, std::uint64_t scene_key, const scene::Tile& tile) {
  graph::Fnv1a64 h;
  h.field(graph::to_hex(pipeline_fingerprint));
  h.field(graph::to_hex(scene_key));
  h.field(tile.id);
  for (int i = 0; i < 3; ++i) {
    add_number(h, tile.box.min(i));
    add_number(h, tile.box.max(i));
  }
  for (const auto& camera : tile.cameras) h.field(camera);
  add_file_content(h, tile.mesh_path);
  return h.value();
}

std::optional<std::uint64_t> read_stored_key(const std::filesystem::path& tile_dir) {
  std::ifstream in(tile_dir / kKeyFile);
  std::string hex;
  if (!(in >> hex) || hex.size() != 16) return std::nullopt;
  try {
    return std::stoull(hex, nullptr, 16);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void store_key(const std::filesystem::path& tile_dir, std::uint64_t key) {
  std::error_code ec;
  std::filesystem::create_directories(tile_dir, ec);  // a pipeline without Bake writes no folder
  if (ec) throw core::FileWriteError("cannot create the folder '" + tile_dir.string() + "': " + ec.message());
  core::write_file_atomically(tile_dir / kKeyFile, [&](std::ostream& out) { out << graph::to_hex(key) << "\n"; });
}

}  // namespace utx::app
