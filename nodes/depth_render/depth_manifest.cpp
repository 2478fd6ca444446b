#include "nodes/depth_render/depth_manifest.h"

#include <fstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"

namespace utx::nodes {
namespace {

std::uint64_t file_size_or_zero(const std::filesystem::path& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  return ec ? 0 : static_cast<std::uint64_t>(size);
}

}  // namespace

void write_depth_manifest(const std::filesystem::path& manifest, const std::string& fingerprint,
                          const DepthMaps& maps) {
  nlohmann::json j;
  j["fingerprint"] = fingerprint;
  j["resolution"] = maps.resolution;
  j["convention"] = "camera-z depth, +inf = no surface";
  const bool any = maps.max_depth >= maps.min_depth;
  j["min_depth"] = any ? nlohmann::json(maps.min_depth) : nlohmann::json();
  j["max_depth"] = any ? nlohmann::json(maps.max_depth) : nlohmann::json();
  nlohmann::json views = nlohmann::json::array();
  for (const DepthMapInfo& v : maps.views)
    views.push_back({{"file", v.path.filename().string()},
                     {"bytes", file_size_or_zero(v.path)},
                     {"width", v.width},
                     {"height", v.height},
                     {"scale", {v.scale.x(), v.scale.y()}}});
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
    for (const auto& v : j.at("views")) {
      DepthMapInfo info;
      info.path = manifest.parent_path() / v.at("file").get<std::string>();
      info.width = v.at("width").get<int>();
      info.height = v.at("height").get<int>();
      info.scale = Eigen::Vector2d(v.at("scale").at(0).get<double>(), v.at("scale").at(1).get<double>());
      // Written after every map was complete and synced: a map of another size is damaged (or was
      // replaced by hand), and the whole set is rendered again.
      if (!v.contains("bytes")) return std::nullopt;  // written before sizes were recorded: stale
      std::error_code ec;
      const auto bytes = std::filesystem::file_size(info.path, ec);
      if (ec || v.at("bytes").get<std::uint64_t>() != bytes) {
        if (problem)
          *problem = info.path.string() + (ec ? " is missing" : " is " + std::to_string(bytes) + " bytes, not the " +
                                                                  std::to_string(v.value("bytes", std::uint64_t{0})) +
                                                                  " its manifest records");
        return std::nullopt;
      }
      maps.views.push_back(std::move(info));
    }
    return maps;
  } catch (const nlohmann::json::exception& e) {
    if (problem) *problem = manifest.string() + " is damaged (" + e.what() + ")";
    return std::nullopt;
  }
}

}  // namespace utx::nodes
