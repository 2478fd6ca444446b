#pragma once
// Tile ids become folder and file names under the output folder (OUT/tiles/<id>/<id>.obj), so they
// are restricted to one safe set: 1 to 64 characters from A-Z a-z 0-9 _ - ., starting with a
// letter or a digit. No separator, no "..", no hidden name, nothing a shell or a file system
// treats specially; `utexgen tile` writes ids of the form <ix>_<iy>.

#include <string>
#include <string_view>

namespace utx::scene {

inline constexpr std::size_t kMaxTileIdLength = 64;

// Empty when `id` is a valid tile id; otherwise what is wrong with it, e.g.
// "contains '/' (allowed: A-Z a-z 0-9 _ - ., starting with a letter or digit)".
std::string tile_id_problem(std::string_view id);

}  // namespace utx::scene
