#pragma once
// What a tile's result depends on, as one key: the pipeline (types, impls, versions, parameters),
// the tile's mesh file, the cameras and photos it may use. A rerun skips a tile whose stored key
// matches, so a crashed or edited run resumes without redoing finished tiles.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "scene/scene.h"

namespace utx::app {

// Hash of the scene-wide inputs every tile sees: every view's name, camera and image file
// (size and modification time; a rewritten photo changes it).
std::uint64_t scene_inputs_key(const scene::Scene& scene);

// Combines the pipeline fingerprint, the scene key and the tile's own inputs (its mesh file's
// content, its box and camera list).
std::uint64_t tile_inputs_key(std::uint64_t pipeline_fingerprint, std::uint64_t scene_key, const scene::Tile& tile);

// The key stored beside a finished tile's outputs, if any.
std::optional<std::uint64_t> read_stored_key(const std::filesystem::path& tile_dir);
// Written only after the tile's outputs are complete (atomically: temp file + rename).
void store_key(const std::filesystem::path& tile_dir, std::uint64_t key);

}  // namespace utx::app
