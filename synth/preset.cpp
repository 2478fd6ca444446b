#include "synth/preset.h"

#include <algorithm>

namespace utx::synth {

namespace {

Preset make(const std::string& name) {
  Preset p;
  p.name = name;
  if (name == "tiny") return p;  // defaults: ~20 photos of 320x240, ~8k faces, 2x2 tiles
  if (name == "small") {
    p.grid_cells_per_tile = 85;
    p.buildings_per_tile = 5;
    p.nadir_x = 6, p.nadir_y = 5;
    p.oblique_x = 4, p.oblique_y = 2;
    p.width = 640, p.height = 480;
    p.eval_width = 480, p.eval_height = 360;
    p.cars_per_photo = 3;
    return p;
  }
  if (name == "medium") {
    p.tiles_x = p.tiles_y = 3;
    p.tile_size = 60.0;
    p.grid_cells_per_tile = 165;
    p.buildings_per_tile = 8;
    p.nadir_x = p.nadir_y = 10;
    p.oblique_x = p.oblique_y = 5;
    p.width = 1280, p.height = 960;
    p.eval_width = 640, p.eval_height = 480;
    p.cars_per_photo = 4;
    return p;
  }
  if (name == "large") {  // the paper's 8x6 tile layout
    p.tiles_x = 8, p.tiles_y = 6;
    p.tile_size = 60.0;
    p.grid_cells_per_tile = 165;
    p.buildings_per_tile = 8;
    p.nadir_x = 24, p.nadir_y = 18;
    p.oblique_x = 12, p.oblique_y = 9;
    p.width = 1280, p.height = 960;
    p.eval_width = 640, p.eval_height = 480;
    p.cars_per_photo = 4;
    return p;
  }
  p.name.clear();
  return p;
}

}  // namespace

std::optional<Preset> preset_by_name(const std::string& name) {
  Preset p = make(name);
  if (p.name.empty()) return std::nullopt;
  return p;
}

std::vector<std::string> preset_names() { return {"tiny", "small", "medium", "large"}; }

Preset with_tile_grid(Preset p, int tiles_x, int tiles_y) {
  auto scaled = [](int count, int to, int from) { return std::max(1, (count * to + from / 2) / from); };
  p.nadir_x = scaled(p.nadir_x, tiles_x, p.tiles_x);
  p.nadir_y = scaled(p.nadir_y, tiles_y, p.tiles_y);
  p.oblique_x = scaled(p.oblique_x, tiles_x, p.tiles_x);
  p.oblique_y = scaled(p.oblique_y, tiles_y, p.tiles_y);
  p.tiles_x = tiles_x;
  p.tiles_y = tiles_y;
  return p;
}

}  // namespace utx::synth
