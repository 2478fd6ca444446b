#pragma once
// tiles.json: {"tiles": [{"id": "0_0", "mesh": "tiles/tile_0_0.ply",
//                         "box": {"min": [x, y, z], "max": [x, y, z]},
//                         "cell": {"min": [x, y], "max": [x, y]}, "cameras": ["img.png", ...]}],
//              "overlap": "copied" | "independent"}
// "cameras" is optional (absent = all views); "cell" (a side null: unbounded) is given for every
// tile or none (then derived from the boxes, scene/tile_cells.h); "overlap" is optional
// (independent); paths are relative to the file; other keys are ignored.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace utx::scene {

// Mesh paths come back absolute-or-relative-to-cwd (joined with the file's folder). Throws
// SceneError naming the file and the tile for every problem, cells that overlap or leave part of
// a box to no tile included.
std::vector<Tile> read_tiles_json(const std::filesystem::path& file);
std::vector<Tile> read_tiles_json(const std::filesystem::path& file, std::vector<std::string>& problems);
// The same on the file's content (tests, fuzzing); `file` names it and locates the meshes.
std::vector<Tile> parse_tiles_json(std::string_view text, const std::filesystem::path& file,
                                   std::vector<std::string>& problems);

// Mesh paths are written relative to the file's folder when possible; cells when any tile has a
// bounded one; "overlap" from the first tile. Atomic.
void write_tiles_json(const std::vector<Tile>& tiles, const std::filesystem::path& file);

}  // namespace utx::scene
