#include "nodes/bake/chart.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "nodes/common/triangle_raster.h"

namespace utx::nodes::bake {
namespace {

// Overlap detection rasterises the patch once; a patch that covers a whole large photo at a high
// texel density is checked on a coarser grid instead (faces that do not overlap never conflict at
// any scale, so coarsening can only miss overlaps smaller than a coarse texel).
constexpr double kMaxOverlapGridTexels = 32.0 * 1024 * 1024;

struct ProjectedPatch {
  const scene::TriangleMesh* mesh = nullptr;
  const TexturePatch* patch = nullptr;
  std::vector<Eigen::Vector2d> texel;  // per patch vertex: photo pixel * texel density
  std::vector<std::uint8_t> valid;
  // Per patch vertex, for connected_pieces: a union-find parent (itself when idle) and a piece
  // index (-1 when idle).
  mutable std::vector<std::uint32_t> scratch_parent;
  mutable std::vector<std::int64_t> scratch_piece;

  std::uint32_t local(std::uint32_t tile_vertex) const {
    return static_cast<std::uint32_t>(patch->local_index(tile_vertex));
  }
  const Eigen::Vector2d& at(std::uint32_t tile_vertex) const { return texel[local(tile_vertex)]; }
};

bool share_vertex(const scene::Face& a, const scene::Face& b) {
  for (auto va : a)
    for (auto vb : b)
      if (va == vb) return true;
  return false;
}

double signed_area2(const ProjectedPatch& pp, const scene::Face& f) {
  return orient(pp.at(f[0]), pp.at(f[1]), pp.at(f[2]));
}

// Splits `faces` into those that can share one chart (consistent orientation, no texel claimed
// twice by faces that are not neighbours) and the rest.
void select_overlap_free(const ProjectedPatch& pp, const std::vector<std::uint32_t>& faces,
                         std::vector<std::uint32_t>& accepted, std::vector<std::uint32_t>& rest) {
  const auto& mesh_faces = pp.mesh->faces;
  double total_area = 0;
  for (auto f : faces) total_area += signed_area2(pp, mesh_faces[f]);
  const double orientation = total_area >= 0 ? 1.0 : -1.0;

  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  std::vector<std::uint32_t> oriented;
  for (auto f : faces) {
    if (signed_area2(pp, mesh_faces[f]) * orientation < 0) {
      rest.push_back(f);
      continue;
    }
    oriented.push_back(f);
    for (auto v : mesh_faces[f]) {
      lo = lo.cwiseMin(pp.at(v));
      hi = hi.cwiseMax(pp.at(v));
    }
  }
  if (oriented.empty()) return;
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(1.0);
  const double grid_scale = std::min(1.0, std::sqrt(kMaxOverlapGridTexels / (extent.x() * extent.y())));
  const Eigen::Vector2d grid_origin(std::floor(lo.x() * grid_scale), std::floor(lo.y() * grid_scale));
  const int width = static_cast<int>(std::ceil(hi.x() * grid_scale) - grid_origin.x()) + 1;
  const int height = static_cast<int>(std::ceil(hi.y() * grid_scale) - grid_origin.y()) + 1;
  std::vector<std::int32_t> owner(static_cast<std::size_t>(width) * height, -1);
  const auto grid_point = [&](std::uint32_t v) -> Eigen::Vector2d { return pp.at(v) * grid_scale - grid_origin; };

  std::vector<std::size_t> claimed;
  for (auto f : oriented) {
    const scene::Face& face = mesh_faces[f];
    claimed.clear();
    bool conflict = false;
    rasterize_triangle(grid_point(face[0]), grid_point(face[1]), grid_point(face[2]), width, height,
                       [&](int i, int j, double, double, double) {
                         const std::size_t cell = static_cast<std::size_t>(j) * width + i;
                         const std::int32_t other = owner[cell];
                         if (other >= 0 && !share_vertex(face, mesh_faces[static_cast<std::uint32_t>(other)]))
                           conflict = true;
                         claimed.push_back(cell);
                       });
    if (conflict) {
      rest.push_back(f);
      continue;
    }
    for (auto cell : claimed) owner[cell] = static_cast<std::int32_t>(f);
    accepted.push_back(f);
  }
}


// Connected pieces (through shared vertices) of an overlap-free face set, each in ascending face order.
// A tile face with its corners as patch vertex indices, so cutting charts again and again does
// not look the corners up each time.
struct LocalFace {
  std::uint32_t face;
  std::array<std::uint32_t, 3> corner;
};

// Connected pieces (through shared vertices) of a face set in ascending face order; each piece
// keeps that order.
std::vector<std::vector<LocalFace>> connected_pieces(const ProjectedPatch& pp, const std::vector<LocalFace>& faces) {
  // Union-find over the patch's vertex numbering in the patch's scratch arrays, reset afterwards
  // by the vertices touched: charts are cut many times, and fresh arrays of the whole patch per
  // cut would cost more than the faces.
  std::vector<std::uint32_t>& parent = pp.scratch_parent;
  std::vector<std::int64_t>& piece_of_root = pp.scratch_piece;
  const auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const auto join = [&](std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  for (const LocalFace& f : faces) {
    join(f.corner[0], f.corner[1]);
    join(f.corner[0], f.corner[2]);
  }
  std::vector<std::vector<LocalFace>> pieces;
  for (const LocalFace& f : faces) {
    const std::uint32_t root = find(f.corner[0]);
    if (piece_of_root[root] < 0) {
      piece_of_root[root] = static_cast<std::int64_t>(pieces.size());
      pieces.emplace_back();
    }
    pieces[static_cast<std::size_t>(piece_of_root[root])].push_back(f);
  }
  for (const LocalFace& f : faces)
    for (const std::uint32_t v : f.corner) {
      parent[v] = v;
      piece_of_root[v] = -1;
    }
  return pieces;
}

std::vector<LocalFace> with_corners(const ProjectedPatch& pp, std::vector<std::uint32_t> faces) {
  std::sort(faces.begin(), faces.end());
  std::vector<LocalFace> out;
  out.reserve(faces.size());
  for (const std::uint32_t f : faces) {
    const auto& face = pp.mesh->faces[f];
    out.push_back({f, {pp.local(face[0]), pp.local(face[1]), pp.local(face[2])}});
  }
  return out;
}

// A chart whose faces leave most of its rectangle empty (a long spur off a compact body, an L)
// wastes the page even when packed by its outline: it is cut along the straight line, across x or
// y, that shrinks the rectangles most (31 positions evenly across the chart), as
// long as the pieces' padded rectangles come to less than the whole's by a margin (kSplitGain:
// a cut adds padding around both pieces, and the packer fills part of a rectangle's empty
// corners anyway); the pieces are cut again. Both sides of a cut sample the same photo through the same mapping, so the cut shows
// no colour step.
constexpr double kSplitGain = 0.97;
constexpr double kMinSplitArea = 32.0 * 32.0;
constexpr int kSplitBins = 32;
// Charts whose faces cover this much of their padded rectangle are left whole without a search.
constexpr double kCompactFill = 0.8;
constexpr int kMaxSplitDepth = 6;

struct Box {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  void add(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  double padded_area(int padding) const {
    const Eigen::Vector2d extent = (hi - lo).array() + 1.0 + 2.0 * padding;
    return extent.x() * extent.y();
  }
};

void split_sparse(const ProjectedPatch& pp, const std::vector<LocalFace>& faces, int padding, int depth,
                  std::vector<std::vector<std::uint32_t>>& out) {
  const auto keep_whole = [&] {
    std::vector<std::uint32_t> ids;
    ids.reserve(faces.size());
    for (const LocalFace& f : faces) ids.push_back(f.face);
    out.push_back(std::move(ids));
  };
  const std::size_t n = faces.size();
  std::vector<Box> box(n);
  Box whole;
  double face_area = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& corner = faces[k].corner;
    const Eigen::Vector2d& a = pp.texel[corner[0]];
    const Eigen::Vector2d& b = pp.texel[corner[1]];
    const Eigen::Vector2d& c = pp.texel[corner[2]];
    box[k].lo = a.cwiseMin(b).cwiseMin(c);
    box[k].hi = a.cwiseMax(b).cwiseMax(c);
    face_area += std::fabs(orient(a, b, c)) / 2;
    whole.add(box[k]);
  }
  if (depth == 0 || n < 2 || whole.padded_area(padding) < kMinSplitArea ||
      face_area >= kCompactFill * whole.padded_area(padding)) {
    keep_whole();
    return;
  }
  // Cuts at the boundaries of kSplitBins equal bins of the face centres along each axis (as
  // binned bounding-volume builders do): linear in the faces, where sorting them was not.
  double best_cost = whole.padded_area(padding) * kSplitGain;
  int best_axis = -1;
  double best_cut = 0;
  for (int axis = 0; axis < 2; ++axis) {
    const double lo = whole.lo[axis], extent = whole.hi[axis] - whole.lo[axis];
    if (!(extent > 0)) continue;
    std::array<Box, kSplitBins> bins;
    const auto bin_of = [&](std::size_t k) {
      const double centre = (box[k].lo[axis] + box[k].hi[axis]) / 2;
      return std::clamp(static_cast<int>((centre - lo) / extent * kSplitBins), 0, kSplitBins - 1);
    };
    for (std::size_t k = 0; k < n; ++k) bins[static_cast<std::size_t>(bin_of(k))].add(box[k]);
    std::array<Box, kSplitBins + 1> suffix;
    for (int k = kSplitBins; k-- > 0;) {
      suffix[static_cast<std::size_t>(k)] = suffix[static_cast<std::size_t>(k) + 1];
      suffix[static_cast<std::size_t>(k)].add(bins[static_cast<std::size_t>(k)]);
    }
    Box prefix;
    for (int k = 1; k < kSplitBins; ++k) {
      prefix.add(bins[static_cast<std::size_t>(k) - 1]);
      const Box& rest = suffix[static_cast<std::size_t>(k)];
      if (!(prefix.hi[axis] >= prefix.lo[axis]) || !(rest.hi[axis] >= rest.lo[axis])) continue;  // a side is empty
      const double cost = prefix.padded_area(padding) + rest.padded_area(padding);
      if (cost < best_cost) {
        best_cost = cost;
        best_axis = axis;
        best_cut = k;
      }
    }
  }
  if (best_axis < 0) {
    keep_whole();
    return;
  }
  std::vector<LocalFace> below, above;
  {
    const double lo = whole.lo[best_axis], extent = whole.hi[best_axis] - whole.lo[best_axis];
    for (std::size_t k = 0; k < n; ++k) {
      const double centre = (box[k].lo[best_axis] + box[k].hi[best_axis]) / 2;
      const int bin = std::clamp(static_cast<int>((centre - lo) / extent * kSplitBins), 0, kSplitBins - 1);
      (bin < best_cut ? below : above).push_back(faces[k]);
    }
  }
  // A side may fall apart into pieces that touch nowhere; each is a chart of its own.
  for (auto* side : {&below, &above})
    for (const auto& piece : connected_pieces(pp, *side)) split_sparse(pp, piece, padding, depth - 1, out);
}

Chart lay_out(const ProjectedPatch& pp, std::vector<std::uint32_t> faces, std::uint32_t patch_index,
              const ChartOptions& options) {
  Chart chart;
  chart.view = pp.patch->view;
  chart.patch = patch_index;
  chart.faces = std::move(faces);
  for (auto f : chart.faces)
    for (auto v : pp.mesh->faces[f]) chart.vertices.push_back(v);
  std::sort(chart.vertices.begin(), chart.vertices.end());
  chart.vertices.erase(std::unique(chart.vertices.begin(), chart.vertices.end()), chart.vertices.end());
  const auto chart_local = [&](std::uint32_t v) {
    return static_cast<std::uint32_t>(std::lower_bound(chart.vertices.begin(), chart.vertices.end(), v) -
                                      chart.vertices.begin());
  };
  chart.corners.reserve(chart.faces.size());
  for (auto f : chart.faces) {
    const auto& face = pp.mesh->faces[f];
    chart.corners.push_back({chart_local(face[0]), chart_local(face[1]), chart_local(face[2])});
  }

  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  for (auto v : chart.vertices) {
    lo = lo.cwiseMin(pp.at(v));
    hi = hi.cwiseMax(pp.at(v));
  }
  // Cap the chart at the page size by scaling; 2 texels of slack absorb the rounding of the bounds.
  const double limit = options.max_size - 2.0 * options.padding - 2.0;
  const double extent = (hi - lo).maxCoeff();
  double fit = 1;
  if (extent > limit) {
    fit = limit / extent;
    chart.scaled_to_fit = true;
  }
  lo *= fit;
  hi *= fit;
  chart.scale = options.texel_density * fit;
  chart.origin = Eigen::Vector2d(std::floor(lo.x()) - options.padding, std::floor(lo.y()) - options.padding);
  chart.width = static_cast<int>(std::ceil(hi.x()) - std::floor(lo.x())) + 2 * options.padding;
  chart.height = static_cast<int>(std::ceil(hi.y()) - std::floor(lo.y())) + 2 * options.padding;
  chart.width = std::max(chart.width, 1 + 2 * options.padding);
  chart.height = std::max(chart.height, 1 + 2 * options.padding);
  chart.texel_uv.reserve(chart.vertices.size());
  for (auto v : chart.vertices) chart.texel_uv.push_back(pp.at(v) * fit - chart.origin);
  return chart;
}

}  // namespace

PatchCharts make_patch_charts(const scene::TriangleMesh& mesh, const scene::View& view, const TexturePatch& patch,
                              std::uint32_t patch_index, const ChartOptions& options) {
  ProjectedPatch pp;
  pp.mesh = &mesh;
  pp.patch = &patch;
  pp.texel.resize(patch.vertices.size());
  pp.valid.resize(patch.vertices.size(), 0);
  pp.scratch_parent.resize(patch.vertices.size());
  std::iota(pp.scratch_parent.begin(), pp.scratch_parent.end(), 0u);
  pp.scratch_piece.assign(patch.vertices.size(), -1);
  for (std::size_t k = 0; k < patch.vertices.size(); ++k) {
    Eigen::Vector2d pixel;
    if (view.camera.project(mesh.vertices[patch.vertices[k]].cast<double>(), pixel) && pixel.allFinite()) {
      pp.texel[k] = pixel * options.texel_density;
      pp.valid[k] = 1;
    }
  }

  PatchCharts result;
  std::vector<std::uint32_t> remaining;
  remaining.reserve(patch.faces.size());
  for (auto f : patch.faces) {
    bool projectable = true;
    for (auto v : mesh.faces[f]) {
      const std::int64_t k = patch.local_index(v);
      if (k < 0)
        throw std::invalid_argument("patch " + std::to_string(patch_index) + ": face " + std::to_string(f) +
                                    " uses vertex " + std::to_string(v) + " missing from the patch's vertex list");
      projectable = projectable && pp.valid[static_cast<std::size_t>(k)];
    }
    (projectable ? remaining : result.unprojectable_faces).push_back(f);
  }

  for (bool first_round = true; !remaining.empty(); first_round = false) {
    std::vector<std::uint32_t> accepted, rest;
    select_overlap_free(pp, remaining, accepted, rest);
    if (first_round) result.split_faces = rest.size();
    for (const auto& piece : connected_pieces(pp, with_corners(pp, std::move(accepted)))) {
      std::vector<std::vector<std::uint32_t>> parts;
      split_sparse(pp, piece, options.padding, kMaxSplitDepth, parts);
      for (auto& part : parts) result.charts.push_back(lay_out(pp, std::move(part), patch_index, options));
    }
    remaining = std::move(rest);
  }
  return result;
}

}  // namespace utx::nodes::bake
