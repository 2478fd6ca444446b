#pragma once
// What a tile's result depends on besides the pipeline, as fields of its key (graph/tile_results.h):
// the tile's mesh file, the cameras and photos it may use; and where the keys are kept. A rerun
// skips a tile whose stored key matches, so a crashed or edited run resumes without redoing
// finished tiles.

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/hash.h"
#include "graph/tile_results.h"
#include "scene/scene.h"

namespace utx::app {

// Hash of the scene-wide inputs every tile sees: every view's name, camera and image file
// (size and modification time; a rewritten photo changes it).
std::uint64_t scene_inputs_key(const scene::Scene& scene);

// The tile's own source fields for its key (graph/tile_results.h, after the pipeline's
// fingerprint): the scene key, the tile's id, box and camera list, and its mesh file's content.
void add_tile_source_fields(core::Fnv1a64& key, std::uint64_t scene_key, const scene::Tile& tile);

// Keys kept in each tile's folder, OUT/tiles/<id>/.utexgen-key, written only after the tile's
// outputs are complete (atomically: temp file + rename), with the size and checksum of every file
// the folder then holds. A kept key counts only while those files are all there as written: a
// deleted OBJ or a truncated page makes the tile run again instead of being skipped.
class TileFolderResults final : public graph::TileResultStore {
 public:
  explicit TileFolderResults(std::filesystem::path tiles_dir) : tiles_dir_(std::move(tiles_dir)) {}
  std::optional<std::uint64_t> stored_key(const std::string& tile) const override;
  void store_key(const std::string& tile, std::uint64_t key) override;
  // Removes the tile's folder unless its stored key is `key`: old results of a tile that failed
  // now were made from other inputs (or the key would match), and nothing in OUT/tiles may be
  // taken for a result of the current inputs.
  void drop_outdated(const std::string& tile, std::optional<std::uint64_t> key) override;
  // What stored_key found wrong with kept results so far, one line per tile ("tile 'ID': ..."),
  // for the caller to report. Safe to call while other threads use the store.
  std::vector<std::string> damaged() const;

 private:
  std::filesystem::path tiles_dir_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::string> damaged_;  // tile -> what is wrong
};

}  // namespace utx::app
