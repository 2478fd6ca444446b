#pragma once
// tiles.json: {"tiles": [{"id": "0_0", "mesh": "tiles/tile_0_0.ply",
//                         "box": {"min": [x, y, z], "max": [x, y, z]},
//                         "cell": {"min": [x, y], "max": [x, y]}, "cameras": ["img.png", ...]}],
//              "overlap": "copied" | "independent"}
// "cameras" is optional (absent = all views); "cell" (a side null: unbounded) is given for every
// tile or none (then derived from the boxes, scene/tile_cells.h); "overlap" is optional
// (independent); paths are relative to the file; other keys are ignored.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace utx::scene {

// Room for a million tiles of about a kilobyte each, or a hundred thousand that each name some
// three hundred photos; the limit keeps a wrong path (a mesh, a photo archive) from being read
// whole, and the parser's memory, a few times the text, within what such a scene's machine has.
inline constexpr std::uintmax_t kTilesJsonMaxBytes = std::uintmax_t{1} << 30;

// Mesh paths come back absolute-or-relative-to-cwd (joined with the file's folder). Throws
// SceneError naming the file and the tile for every problem, cells that overlap or leave part of
// a box to no tile included; a file that is not a regular file of at most kTilesJsonMaxBytes is
// refused before it is read.
std::vector<Tile> read_tiles_json(const std::filesystem::path& file);
std::vector<Tile> read_tiles_json(const std::filesystem::path& file, std::vector<std::string>& problems);
// The same on the file's content (tests, fuzzing); `file` names it and locates the meshes.
std::vector<Tile> parse_tiles_json(std::string_view text, const std::filesystem::path& file,
                                   std::vector<std::string>& problems);

// Mesh paths are written relative to the file's folder when possible; cells when any tile has a
// bounded one; "overlap" from the first tile. Atomic.
void write_tiles_json(const std::vector<Tile>& tiles, const std::filesystem::path& file);

}  // namespace utx::scene
