#include "nodes/depth_render/depth_manifest.h"

#include <fstream>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "core/atomic_file.h"
#include "core/hash.h"

namespace utx::nodes {
namespace {

core::FileStamp stamp_or_empty(const std::filesystem::path& file) {
  return core::stamp_of_file(file).value_or(core::FileStamp{});
}

}  // namespace

void write_depth_manifest(const std::filesystem::path& manifest, const std::string& fingerprint,
                          const DepthMaps& maps) {
  nlohmann::json j;
  j["fingerprint"] = fingerprint;
  j["resolution"] = maps.resolution;
  j["convention"] = "16-bit codes: camera-z depth = nearest + step * code, code 65535 = no surface";
  const bool any = maps.max_depth >= maps.min_depth;
  j["min_depth"] = any ? nlohmann::json(maps.min_depth) : nlohmann::json();
  j["max_depth"] = any ? nlohmann::json(maps.max_depth) : nlohmann::json();
  // Read back once here, while the maps are still in the page cache, so that a reuse can tell a
  // map replaced by another of the same size (another view's) from the one written.
  std::vector<core::FileStamp> stamps(maps.views.size());
  tbb::parallel_for(std::size_t{0}, maps.views.size(), [&](std::size_t i) { stamps[i] = stamp_or_empty(maps.views[i].path); });
  nlohmann::json views = nlohmann::json::array();
  for (std::size_t i = 0; i < maps.views.size(); ++i) {
    const DepthMapInfo& v = maps.views[i];
    views.push_back({{"file", v.path.filename().string()},
                     {"bytes", stamps[i].size},
                     {"checksum", core::to_hex(stamps[i].checksum)},
                     {"width", v.width},
                     {"height", v.height},
                     {"scale", {v.scale.x(), v.scale.y()}},
                     {"nearest", v.codes.nearest},
                     {"step", v.codes.step}});
  }
  j["views"] = std::move(views);
  core::write_file_atomically(manifest, [&](std::ostream& out) { out << j.dump(1) << '\n'; });
}

std::optional<DepthMaps> read_depth_manifest(const std::filesystem::path& manifest, const std::string& fingerprint,
                                             std::string* problem) {
  std::ifstream in(manifest);
  if (!in) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  // A manifest that is not ours or is damaged only means "render again".
  if (j.is_discarded() || !j.is_object() || j.value("fingerprint", std::string()) != fingerprint) return std::nullopt;
  try {
    DepthMaps maps;
    maps.resolution = j.at("resolution").get<double>();
    if (!j.at("min_depth").is_null()) {
      maps.min_depth = j.at("min_depth").get<float>();
      maps.max_depth = j.at("max_depth").get<float>();
    }
    const nlohmann::json& views = j.at("views");
    std::vector<std::uint64_t> recorded_bytes;
    std::vector<std::string> recorded_checksums;
    for (const auto& v : views) {
      DepthMapInfo info;
      info.path = manifest.parent_path() / v.at("file").get<std::string>();
      info.width = v.at("width").get<int>();
      info.height = v.at("height").get<int>();
      info.scale = Eigen::Vector2d(v.at("scale").at(0).get<double>(), v.at("scale").at(1).get<double>());
      // An older manifest: stale.
      if (!v.contains("bytes") || !v.contains("checksum") || !v.contains("nearest")) return std::nullopt;
      info.codes.nearest = v.at("nearest").get<double>();
      info.codes.step = v.at("step").get<double>();
      recorded_bytes.push_back(v.at("bytes").get<std::uint64_t>());
      recorded_checksums.push_back(v.at("checksum").get<std::string>());
      maps.views.push_back(std::move(info));
    }
    // Written after every map was complete and synced: a map of another size or content is damaged
    // (or was replaced by hand), and the whole set is rendered again.
    std::vector<std::optional<core::FileStamp>> on_disk(maps.views.size());
    tbb::parallel_for(std::size_t{0}, maps.views.size(),
                      [&](std::size_t i) { on_disk[i] = core::stamp_of_file(maps.views[i].path); });
    for (std::size_t i = 0; i < maps.views.size(); ++i) {
      const std::string file = maps.views[i].path.string();
      std::string why;
      if (!on_disk[i])
        why = file + " is missing";
      else if (on_disk[i]->size != recorded_bytes[i])
        why = file + " is " + std::to_string(on_disk[i]->size) + " bytes, not the " + std::to_string(recorded_bytes[i]) +
              " its manifest records";
      else if (core::to_hex(on_disk[i]->checksum) != recorded_checksums[i])
        why = file + " does not have the checksum its manifest records (replaced by another map, or altered)";
      if (!why.empty()) {
        if (problem) *problem = why;
        return std::nullopt;
      }
    }
    return maps;
  } catch (const nlohmann::json::exception& e) {
    if (problem) *problem = manifest.string() + " is damaged (" + e.what() + ")";
    return std::nullopt;
  }
}

}  // namespace utx::nodes
