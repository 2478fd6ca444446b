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
  int nadir_x = 2, nadir_y = 2;   // nadir photo grid
  int oblique_x = 1, oblique_y = 2;  // oblique sites, four photos (E, W, N, S) each
  int width = 320, height = 240;  // photo size
  int supersample = 2;            // samples per pixel along each axis
  int eval_width = 320, eval_height = 240;
  int cars_per_photo = 2;
  double eval_gsd = 0.08;         // metres per pixel of the nadir evaluation cameras
};

std::optional<Preset> preset_by_name(const std::string& name);
std::vector<std::string> preset_names();

}  // namespace utx::synth
