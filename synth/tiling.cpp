#include "synth/tiling.h"

#include <unordered_map>

#include "synth/rng.h"

namespace utx::synth {

std::vector<TileMesh> cut_tiles(const scene::TriangleMesh& truth, const TileGrid& grid, double overlap,
                                double jitter, std::uint64_t seed) {
  std::vector<TileMesh> tiles;
  const double grow = overlap * grid.tile_size;
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      TileMesh tile;
      tile.id = std::to_string(i) + "_" + std::to_string(j);
      tile.i = i, tile.j = j;
      const double x0 = grid.origin_x + i * grid.tile_size - grow, x1 = grid.origin_x + (i + 1) * grid.tile_size + grow;
      const double y0 = grid.origin_y + j * grid.tile_size - grow, y1 = grid.origin_y + (j + 1) * grid.tile_size + grow;
      // One expression per line, so neighbouring cells share it exactly.
      auto line_x = [&](int k) { return grid.origin_x + k * grid.tile_size; };
      auto line_y = [&](int k) { return grid.origin_y + k * grid.tile_size; };
      if (i > 0) tile.cell.min_x = line_x(i);
      if (i < grid.nx - 1) tile.cell.max_x = line_x(i + 1);
      if (j > 0) tile.cell.min_y = line_y(j);
      if (j < grid.ny - 1) tile.cell.max_y = line_y(j + 1);
      const std::uint64_t tile_seed = hash_combine(seed, static_cast<std::uint64_t>(j * grid.nx + i));
      std::unordered_map<std::uint32_t, std::uint32_t> remap;
      for (const scene::Face& f : truth.faces) {
        const Eigen::Vector3f c = (truth.vertices[f[0]] + truth.vertices[f[1]] + truth.vertices[f[2]]) / 3.0f;
        if (c.x() < x0 || c.x() >= x1 || c.y() < y0 || c.y() >= y1) continue;
        scene::Face out;
        for (int k = 0; k < 3; ++k) {
          auto [it, inserted] = remap.try_emplace(f[k], static_cast<std::uint32_t>(tile.mesh.vertices.size()));
          if (inserted) {
            Rng rng(tile_seed, Stream::TileJitter, f[k]);
            const Eigen::Vector3f offset(static_cast<float>(rng.uniform(-jitter, jitter)),
                                         static_cast<float>(rng.uniform(-jitter, jitter)),
                                         static_cast<float>(rng.uniform(-jitter, jitter)));
            tile.mesh.vertices.push_back(truth.vertices[f[k]] + offset);
          }
          out[k] = it->second;
        }
        tile.mesh.faces.push_back(out);
      }
      const scene::Box3 extent = tile.mesh.bounds();
      // The grown cell, widened to the faces whose centroid is inside it.
      tile.box.min = Eigen::Vector3d(x0, y0, extent.min.z()).cwiseMin(extent.min);
      tile.box.max = Eigen::Vector3d(x1, y1, extent.max.z()).cwiseMax(extent.max);
      tiles.push_back(std::move(tile));
    }
  }
  return tiles;
}

}  // namespace utx::synth
