#pragma once
// The ground truth of a synthetic scene as functions of position: terrain height, buildings,
// albedo with fine detail, and sun + sky shading. Everything else (meshes, photos, truth renders)
// is derived from a World, which is itself a pure function of (preset, seed).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "synth/preset.h"

namespace utx::synth {

// The regular tile layout; tiles.json boxes extend each cell by the mesh overlap.
struct TileGrid {
  double origin_x = 0, origin_y = 0, tile_size = 1;
  int nx = 1, ny = 1;
  // Cell of a ground position, clamped into the grid.
  void cell_of(double x, double y, int& i, int& j) const;
  double x_min() const { return origin_x; }
  double y_min() const { return origin_y; }
  double x_max() const { return origin_x + nx * tile_size; }
  double y_max() const { return origin_y + ny * tile_size; }
};

struct Hill {
  double x, y, radius, height;
};

struct Building {
  double x0, y0, x1, y1;  // axis-aligned footprint
  double base_z, roof_z;
  Eigen::Vector3f roof_albedo, wall_albedo;
};

struct Sun {
  Eigen::Vector3d direction = Eigen::Vector3d(0.4, 0.3, 0.866).normalized();  // towards the sun
  Eigen::Vector3f sun_radiance = Eigen::Vector3f(0.75f, 0.72f, 0.66f);
  Eigen::Vector3f sky_radiance = Eigen::Vector3f(0.28f, 0.31f, 0.36f);
};

class World {
 public:
  World(const Preset& preset, std::uint64_t seed);

  const Preset& preset() const { return preset_; }
  std::uint64_t seed() const { return seed_; }
  const TileGrid& grid() const { return grid_; }
  const std::vector<Hill>& hills() const { return hills_; }
  const std::vector<Building>& buildings() const { return buildings_; }
  const Sun& sun() const { return sun_; }

  double terrain_height(double x, double y) const;
  // Building whose footprint (grown by `margin`) contains (x, y), or -1.
  int building_at(double x, double y, double margin = 0) const;

  // Reflectance of the surface at `point` with geometric `normal`; works for any mesh that
  // approximates the truth (jittered tile meshes, other tools' meshes).
  Eigen::Vector3f albedo(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const;
  // Sun (Lambert) + sky; shadows are left out so the truth stays a function of the surface alone.
  Eigen::Vector3f shading(const Eigen::Vector3d& normal) const;
  // What a perfect texturer can recover: albedo x shading.
  Eigen::Vector3f true_colour(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const {
    return albedo(point, normal).cwiseProduct(shading(normal));
  }

 private:
  Eigen::Vector3f ground_albedo(double x, double y) const;
  void place_buildings();
  void build_lookup();

  Preset preset_;
  std::uint64_t seed_;
  TileGrid grid_;
  std::vector<Hill> hills_;
  std::vector<Building> buildings_;
  Sun sun_;
  // Building lookup: a coarse grid of building indices.
  double lookup_cell_ = 8.0;
  int lookup_nx_ = 0, lookup_ny_ = 0;
  std::vector<std::vector<int>> lookup_;
};

}  // namespace utx::synth
