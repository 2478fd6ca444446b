#include "synth/truth_mesh.h"

#include <algorithm>
#include <cmath>

namespace utx::synth {

namespace {

// A grid of (nu+1) x (nv+1) vertices spanned by origin + u*du + v*dv, two triangles per cell,
// wound so the normal points along du x dv.
void add_grid(scene::TriangleMesh& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& du,
              const Eigen::Vector3d& dv, int nu, int nv) {
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  for (int v = 0; v <= nv; ++v)
    for (int u = 0; u <= nu; ++u) mesh.vertices.push_back((origin + du * u + dv * v).cast<float>());
  auto id = [&](int u, int v) { return base + static_cast<std::uint32_t>(v * (nu + 1) + u); };
  for (int v = 0; v < nv; ++v) {
    for (int u = 0; u < nu; ++u) {
      mesh.faces.push_back({id(u, v), id(u + 1, v), id(u + 1, v + 1)});
      mesh.faces.push_back({id(u, v), id(u + 1, v + 1), id(u, v + 1)});
    }
  }
}

}  // namespace

scene::TriangleMesh build_truth_mesh(const World& world) {
  const TileGrid& g = world.grid();
  const int nx = g.nx * world.preset().grid_cells_per_tile;
  const int ny = g.ny * world.preset().grid_cells_per_tile;
  const double step = g.tile_size / world.preset().grid_cells_per_tile;

  scene::TriangleMesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double x = g.x_min() + i * step, y = g.y_min() + j * step;
      mesh.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(world.terrain_height(x, y)));
    }
  }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      mesh.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }

  for (const Building& b : world.buildings()) {
    const double w = b.x1 - b.x0, d = b.y1 - b.y0, h = b.roof_z - b.base_z;
    const int nu = std::max(1, static_cast<int>(std::ceil(w / step)));
    const int nv = std::max(1, static_cast<int>(std::ceil(d / step)));
    // Walls are flat: a coarser subdivision keeps the face budget for terrain and roofs.
    const double wall_step = 2.5 * step;
    const int nh = std::max(1, static_cast<int>(std::ceil(h / wall_step)));
    const int nwu = std::max(1, static_cast<int>(std::ceil(w / wall_step)));
    const int nwv = std::max(1, static_cast<int>(std::ceil(d / wall_step)));
    const Eigen::Vector3d ex(w / nu, 0, 0), ey(0, d / nv, 0), ez(0, 0, h / nh);
    const Eigen::Vector3d wx(w / nwu, 0, 0), wy(0, d / nwv, 0);
    add_grid(mesh, {b.x0, b.y0, b.roof_z}, ex, ey, nu, nv);     // roof, up
    add_grid(mesh, {b.x0, b.y0, b.base_z}, wx, ez, nwu, nh);    // south wall, -y
    add_grid(mesh, {b.x1, b.y1, b.base_z}, -wx, ez, nwu, nh);   // north wall, +y
    add_grid(mesh, {b.x1, b.y0, b.base_z}, wy, ez, nwv, nh);    // east wall, +x
    add_grid(mesh, {b.x0, b.y1, b.base_z}, -wy, ez, nwv, nh);   // west wall, -x
  }
  return mesh;
}

}  // namespace utx::synth
