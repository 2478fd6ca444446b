#pragma once
// Cutting one large mesh into a grid of overlapping tiles and assigning each tile the photos
// that see it: the "tiling and assigning inputs" step of the method (seed 000, section 3.1).

#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/scene.h"
#include "scene/tile_cells.h"

namespace utx::scene {

struct GridOptions {
  int nx = 1, ny = 1;
  // Each cell is grown on every side by this fraction of its size; a face belongs to every
  // grown cell that contains its centroid, so neighbouring tiles share a band of faces.
  double overlap = 0.01;
  std::string check() const;  // empty when valid, otherwise what is wrong
};

struct GridCell {
  int ix = 0, iy = 0;
  std::string id;  // "<ix>_<iy>"
  Box3 grown_box;  // z spans the whole mesh
  // Inner cells exclude their upper x/y edge so that, without overlap, a centroid lying exactly
  // on a cell edge belongs to one cell only.
  bool open_max_x = false, open_max_y = false;
  // The cell itself, the surface the tile delivers: unbounded on the grid's outer sides.
  TileCell cell;
};

std::vector<GridCell> grid_cells(const Box3& mesh_bounds, const GridOptions& options);

// The faces whose centroid lies in `cell.grown_box` (x/y only), with their vertices compacted;
// face order follows the input. Vertex colours are kept.
TriangleMesh extract_cell(const TriangleMesh& mesh, const GridCell& cell);

struct AssignOptions {
  // A camera is dropped when its ground sampling distance at the tile is more than this many
  // times the best camera's, so far-away photos do not blur the texture.
  double max_gsd_ratio = 3.0;
  int samples_per_axis = 3;  // box sample grid (corners, edge midpoints, centre for 3)
};

struct CameraAssignment {
  std::vector<std::size_t> views;  // indices into the view list, ascending
  double best_gsd = 0;             // metres per pixel of the best camera (0 if none)
};

// A view sees a box when one of the box's sample points projects into its image in front of it,
// or its optical axis passes through the box (a box larger than the footprint).
CameraAssignment assign_cameras(const Box3& box, const std::vector<View>& views, const AssignOptions& options);

}  // namespace utx::scene
