#pragma once
// Scene sizes of `utexgen synth`: everything that differs between tiny, small, medium and large.

#include <optional>
#include <string>
#include <vector>

namespace utx::synth {

struct Preset {
  std::string name;
  int tiles_x = 2, tiles_y = 2;
  double tile_size = 40.0;        // metres
  int grid_cells_per_tile = 31;   // terrain quads along one tile side
  int buildings_per_tile = 3;
  int nadir_x = 4, nadir_y = 3;   // nadir photo grid
  int oblique_x = 1, oblique_y = 2;  // oblique sites, four photos (E, W, N, S) each
  int width = 320, height = 240;  // photo size
  int supersample = 2;            // samples per pixel along each axis
  int eval_width = 320, eval_height = 240;
  int cars_per_photo = 2;
  // Ground sampling of the nadir evaluation cameras relative to the nadir photos': a texturer cannot
  // recover detail finer than its photos, so scoring at a finer GSD would only measure blur.
  double eval_gsd_ratio = 1.0;
};

std::optional<Preset> preset_by_name(const std::string& name);
std::vector<std::string> preset_names();

// The same survey density over another tile grid: tile size, photo sizes and ground sampling stay,
// the photo plan grows with the area. For scaling runs (same tiles, more of them).
Preset with_tile_grid(Preset preset, int tiles_x, int tiles_y);

}  // namespace utx::synth
