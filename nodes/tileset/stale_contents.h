#pragma once
// After a rerun commits a new tileset.json: removing the contents an earlier run wrote that the new
// tileset no longer references (a tile's pyramid got fewer levels, a tile left the run, the
// quadtree changed shape). A file counts as the Tileset node's own by its name alone, the names
// it writes and nothing else (docs/tileset.md, "Reruns"); the record of an earlier run is not
// needed, so the files of a run killed before it wrote build.json are found too.

#include <cstddef>
#include <filesystem>
#include <set>
#include <string>

namespace utx::nodes::tileset {

// Whether `relative` (a path below OUT/3dtiles, '/'-separated) has a name the Tileset node
// writes its coarser contents under: tiles/<id>/L<k>.glb, merged/r<quadrant digits>.glb, or an
// atomic write's temporary of either in the same folder.
bool is_tileset_content_name(const std::string& relative);

// Removes every file below `out_dir` whose name is_tileset_content_name accepts and whose
// relative path is not in `referenced`, then the tiles/<id> folders this left empty. Only call
// after the tileset.json that `referenced` lists is committed, while no other process writes in
// `out_dir` (utexgen run holds the output lock). Throws std::runtime_error naming the file that
// could not be listed or removed. Returns the number of files removed.
std::size_t remove_stale_contents(const std::filesystem::path& out_dir, const std::set<std::string>& referenced);

}  // namespace utx::nodes::tileset
