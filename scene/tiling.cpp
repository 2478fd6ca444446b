#include "scene/tiling.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace utx::scene {

std::string GridOptions::check() const {
  if (nx < 1 || ny < 1) return "grid must be at least 1x1, got " + std::to_string(nx) + "x" + std::to_string(ny);
  if (nx > 1000 || ny > 1000) return "grid is larger than 1000x1000";
  if (!(overlap >= 0) || overlap > 0.5) return "overlap must lie in [0, 0.5], got " + std::to_string(overlap);
  return {};
}

std::vector<GridCell> grid_cells(const Box3& bounds, const GridOptions& options) {
  std::vector<GridCell> cells;
  const double sx = (bounds.max.x() - bounds.min.x()) / options.nx;
  const double sy = (bounds.max.y() - bounds.min.y()) / options.ny;
  for (int iy = 0; iy < options.ny; ++iy) {
    for (int ix = 0; ix < options.nx; ++ix) {
      GridCell c;
      c.ix = ix;
      c.iy = iy;
      c.id = std::to_string(ix) + "_" + std::to_string(iy);
      // Outer cells reach exactly to the bounds (no rounding gap at the border).
      const double x0 = ix == 0 ? bounds.min.x() : bounds.min.x() + ix * sx;
      const double x1 = ix == options.nx - 1 ? bounds.max.x() : bounds.min.x() + (ix + 1) * sx;
      const double y0 = iy == 0 ? bounds.min.y() : bounds.min.y() + iy * sy;
      const double y1 = iy == options.ny - 1 ? bounds.max.y() : bounds.min.y() + (iy + 1) * sy;
      c.grown_box.min = Eigen::Vector3d(x0 - options.overlap * sx, y0 - options.overlap * sy, bounds.min.z());
      c.grown_box.max = Eigen::Vector3d(x1 + options.overlap * sx, y1 + options.overlap * sy, bounds.max.z());
      c.open_max_x = ix < options.nx - 1;
      c.open_max_y = iy < options.ny - 1;
      if (ix > 0) c.cell.min_x = x0;
      if (ix < options.nx - 1) c.cell.max_x = x1;
      if (iy > 0) c.cell.min_y = y0;
      if (iy < options.ny - 1) c.cell.max_y = y1;
      cells.push_back(c);
    }
  }
  return cells;
}

TriangleMesh extract_cell(const TriangleMesh& mesh, const GridCell& cell) {
  const Box3& b = cell.grown_box;
  TriangleMesh out;
  std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
  const bool has_colours = mesh.vertex_colors.size() == mesh.vertices.size();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3d c = mesh.face_centroid(f);
    const bool beyond_x = cell.open_max_x ? c.x() >= b.max.x() : c.x() > b.max.x();
    const bool beyond_y = cell.open_max_y ? c.y() >= b.max.y() : c.y() > b.max.y();
    if (c.x() < b.min.x() || c.y() < b.min.y() || beyond_x || beyond_y) continue;
    Face face;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.faces[f][k];
      if (remap[v] == UINT32_MAX) {
        remap[v] = static_cast<std::uint32_t>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[v]);
        if (has_colours) out.vertex_colors.push_back(mesh.vertex_colors[v]);
      }
      face[k] = remap[v];
    }
    out.faces.push_back(face);
  }
  return out;
}

namespace {

bool ray_hits_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const Box3& box) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(dir[k]) < 1e-300) {
      if (origin[k] < box.min[k] || origin[k] > box.max[k]) return false;
      continue;
    }
    double a = (box.min[k] - origin[k]) / dir[k], b = (box.max[k] - origin[k]) / dir[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

CameraAssignment assign_cameras(const Box3& box, const std::vector<View>& views, const AssignOptions& options) {
  const int n = std::max(2, options.samples_per_axis);
  std::vector<Eigen::Vector3d> samples;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d a(i / double(n - 1), j / double(n - 1), k / double(n - 1));
        samples.push_back(box.min + a.cwiseProduct(box.size()));
      }

  std::vector<double> gsd(views.size(), std::numeric_limits<double>::infinity());
  for (std::size_t v = 0; v < views.size(); ++v) {
    const Camera& cam = views[v].camera;
    const double focal = std::min(cam.intrinsics().fx, cam.intrinsics().fy);
    bool sees = false;
    double nearest_depth = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : samples) {
      Eigen::Vector2d px;
      if (cam.project(p, px) && cam.in_image(px)) {
        sees = true;
        nearest_depth = std::min(nearest_depth, cam.depth(p));
      }
    }
    const Eigen::Vector3d axis = cam.rotation().row(2).transpose();
    if (!sees && ray_hits_box(cam.center(), axis, box)) {
      sees = true;
      nearest_depth = std::max(0.0, cam.depth(box.center()));
    }
    // Ground sampling distance: metres covered by one pixel at the nearest seen point.
    if (sees) gsd[v] = std::max(nearest_depth, 1e-9) / focal;
  }
  CameraAssignment out;
  if (views.empty()) return out;
  const double best = *std::min_element(gsd.begin(), gsd.end());
  if (!std::isfinite(best)) return out;
  out.best_gsd = best;
  for (std::size_t v = 0; v < views.size(); ++v)
    if (gsd[v] <= options.max_gsd_ratio * best) out.views.push_back(v);
  return out;
}

}  // namespace utx::scene
