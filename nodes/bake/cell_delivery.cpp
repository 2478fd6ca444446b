#include "nodes/bake/cell_delivery.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <tuple>
#include <unordered_map>

#include <Eigen/Geometry>

namespace utx::nodes::bake {
namespace {

// A point of a clipped polygon: a tile vertex (id below the tile's vertex count) or a point on
// the segment between two earlier points.
struct CutPoint {
  std::uint32_t a = 0, b = 0;  // the segment's ends, in their fixed order
  double t = 0;                // position from a to b
  Eigen::Vector3d position;
};

// One side of the cell as a half-plane: axis 0 (x) or 1 (y); min: keep >= line, max: keep < line.
struct CellSide {
  int axis = 0;
  bool min = true;
  double line = 0;
  bool keeps(const Eigen::Vector3d& p) const { return min ? p[axis] >= line : p[axis] < line; }
};

class Clipper {
 public:
  explicit Clipper(const scene::TriangleMesh& mesh) : mesh_(mesh), tile_vertices_(static_cast<std::uint32_t>(mesh.num_vertices())) {}

  Eigen::Vector3d position(std::uint32_t id) const {
    return id < tile_vertices_ ? mesh_.vertices[id].cast<double>() : cuts_[id - tile_vertices_].position;
  }
  const std::vector<CutPoint>& cuts() const { return cuts_; }
  std::uint32_t tile_vertices() const { return tile_vertices_; }

  // Sutherland-Hodgman against one side; the polygon's orientation is kept.
  std::vector<std::uint32_t> clip(const std::vector<std::uint32_t>& polygon, int side_index, const CellSide& side) {
    std::vector<std::uint32_t> out;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const std::uint32_t p = polygon[k], q = polygon[(k + 1) % polygon.size()];
      const bool p_in = side.keeps(position(p)), q_in = side.keeps(position(q));
      if (p_in) out.push_back(p);
      if (p_in != q_in) out.push_back(crossing(p, q, side_index, side));
    }
    // A crossing at a polygon's own vertex repeats it.
    std::vector<std::uint32_t> unique;
    for (std::uint32_t v : out)
      if (unique.empty() || unique.back() != v) unique.push_back(v);
    while (unique.size() > 1 && unique.front() == unique.back()) unique.pop_back();
    return unique;
  }

 private:
  // Where the segment (p, q) meets the side's line; an end lying on the line is that end.
  std::uint32_t crossing(std::uint32_t p, std::uint32_t q, int side_index, const CellSide& side) {
    const Eigen::Vector3d pp = position(p), pq = position(q);
    if (pp[side.axis] == side.line) return p;
    if (pq[side.axis] == side.line) return q;
    // Fixed order of the ends (by position, then id), so every face with this edge gets the same point.
    const bool swap = std::tie(pq.x(), pq.y(), pq.z(), q) < std::tie(pp.x(), pp.y(), pp.z(), p);
    const std::uint32_t a = swap ? q : p, b = swap ? p : q;
    const auto key = std::make_tuple(a, b, side_index);
    if (auto it = made_.find(key); it != made_.end()) return it->second;
    const Eigen::Vector3d pa = swap ? pq : pp, pb = swap ? pp : pq;
    CutPoint cut;
    cut.a = a, cut.b = b;
    cut.t = (side.line - pa[side.axis]) / (pb[side.axis] - pa[side.axis]);
    cut.position = pa + cut.t * (pb - pa);
    cut.position[side.axis] = side.line;
    const std::uint32_t id = tile_vertices_ + static_cast<std::uint32_t>(cuts_.size());
    cuts_.push_back(cut);
    made_.emplace(key, id);
    return id;
  }

  const scene::TriangleMesh& mesh_;
  const std::uint32_t tile_vertices_;
  std::vector<CutPoint> cuts_;
  std::map<std::tuple<std::uint32_t, std::uint32_t, int>, std::uint32_t> made_;
};

// The centroid's coordinate, its three terms summed smallest first: the same bits whatever the
// corners' order, so the copies of a face in two tiles decide alike.
double centroid_coordinate(float a, float b, float c) {
  std::array<double, 3> v{a, b, c};
  std::sort(v.begin(), v.end());
  return (v[0] + v[1] + v[2]) / 3.0;
}

bool centroid_in_cell(const scene::TriangleMesh& mesh, const scene::Face& f, const scene::TileCell& cell) {
  const auto& a = mesh.vertices[f[0]];
  const auto& b = mesh.vertices[f[1]];
  const auto& c = mesh.vertices[f[2]];
  return cell.contains(centroid_coordinate(a.x(), b.x(), c.x()), centroid_coordinate(a.y(), b.y(), c.y()));
}

}  // namespace

TileLayout deliver_cell(const TileLayout& baked, const scene::TileCell& cell, scene::TileOverlap overlap,
                        scene::TriangleMesh& mesh, CellDeliveryCounts& counts) {
  const scene::TriangleMesh& tile = *baked.mesh;
  counts = {};
  std::vector<CellSide> sides;
  if (std::isfinite(cell.min_x)) sides.push_back({0, true, cell.min_x});
  if (std::isfinite(cell.max_x)) sides.push_back({0, false, cell.max_x});
  if (std::isfinite(cell.min_y)) sides.push_back({1, true, cell.min_y});
  if (std::isfinite(cell.max_y)) sides.push_back({1, false, cell.max_y});

  // The delivered triangles, as clipper ids, with their tile face.
  Clipper clipper(tile);
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> source;
  for (std::uint32_t f = 0; f < tile.num_faces(); ++f) {
    const scene::Face& face = tile.faces[f];
    if (overlap == scene::TileOverlap::Copied) {
      if (centroid_in_cell(tile, face, cell)) triangles.push_back({face[0], face[1], face[2]}), source.push_back(f);
      else ++counts.dropped_faces;
      continue;
    }
    std::vector<std::uint32_t> polygon{face[0], face[1], face[2]};
    bool cut = false;
    for (std::size_t s = 0; s < sides.size() && polygon.size() >= 3; ++s) {
      std::vector<std::uint32_t> clipped = clipper.clip(polygon, static_cast<int>(s), sides[s]);
      cut = cut || clipped != polygon;
      polygon = std::move(clipped);
    }
    if (polygon.size() < 3) {
      ++counts.dropped_faces;
      continue;
    }
    if (!cut) {
      triangles.push_back({face[0], face[1], face[2]}), source.push_back(f);
      continue;
    }
    ++counts.cut_faces;
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      const std::array<std::uint32_t, 3> t{polygon[0], polygon[k], polygon[k + 1]};
      // A fan over collinear points of the polygon (a cut through a vertex) has no area.
      const Eigen::Vector3d p0 = clipper.position(t[0]);
      if ((clipper.position(t[1]) - p0).cross(clipper.position(t[2]) - p0).squaredNorm() == 0) continue;
      triangles.push_back(t), source.push_back(f);
    }
  }

  // Delivered vertices: the tile's vertices still used, in tile order, then the cut points.
  const std::uint32_t tile_vertices = clipper.tile_vertices();
  std::vector<std::uint32_t> index(tile_vertices + clipper.cuts().size(), UINT32_MAX);
  for (const auto& t : triangles)
    for (std::uint32_t v : t)
      if (v < tile_vertices) index[v] = 0;
  mesh = scene::TriangleMesh{};
  for (std::uint32_t v = 0; v < tile_vertices; ++v)
    if (index[v] == 0) index[v] = static_cast<std::uint32_t>(mesh.vertices.size()), mesh.vertices.push_back(tile.vertices[v]);
  for (const auto& t : triangles)
    for (std::uint32_t v : t)
      if (v >= tile_vertices && index[v] == UINT32_MAX) index[v] = 0;
  for (std::uint32_t c = 0; c < clipper.cuts().size(); ++c)
    if (index[tile_vertices + c] == 0) {
      index[tile_vertices + c] = static_cast<std::uint32_t>(mesh.vertices.size());
      mesh.vertices.push_back(clipper.cuts()[c].position.cast<float>());
    }
  for (const auto& t : triangles) mesh.faces.push_back({index[t[0]], index[t[1]], index[t[2]]});
  counts.delivered_faces = triangles.size();

  TileLayout out;
  out.tile_id = baked.tile_id;
  out.mesh = &mesh;
  out.origin = baked.origin;
  out.pages = baked.pages;
  out.page_format = baked.page_format;
  out.source_face = source;
  // Charts keep their placement and sampling; their faces, vertices and texture coordinates are
  // the delivered ones.
  std::vector<std::uint32_t> new_chart(baked.charts.size(), kNoChart);
  for (std::uint32_t k = 0; k < triangles.size(); ++k) {
    const std::uint32_t c = baked.face_chart[source[k]];
    if (c == kNoChart) continue;
    if (new_chart[c] == kNoChart) new_chart[c] = 0;
  }
  for (std::uint32_t c = 0; c < baked.charts.size(); ++c) {
    if (new_chart[c] == kNoChart) continue;
    new_chart[c] = static_cast<std::uint32_t>(out.charts.size());
    Chart chart = baked.charts[c];
    chart.faces.clear(), chart.vertices.clear(), chart.corners.clear(), chart.texel_uv.clear();
    out.charts.push_back(std::move(chart));
  }
  // Per chart: clipper id -> chart vertex.
  std::vector<std::unordered_map<std::uint32_t, std::uint32_t>> chart_vertex(out.charts.size());
  for (std::uint32_t k = 0; k < triangles.size(); ++k) {
    const std::uint32_t f = source[k];
    const std::uint32_t c = baked.face_chart[f];
    if (c == kNoChart) continue;
    const Chart& from = baked.charts[c];
    const auto& from_corners = from.corners[baked.face_slot[f]];
    const scene::Face& face = tile.faces[f];
    // Texture coordinate of a clipper id on this face, in the baked chart's texels.
    const auto texel = [&](auto&& self, std::uint32_t id) -> Eigen::Vector2d {
      if (id < tile_vertices) {
        for (int corner = 0; corner < 3; ++corner)
          if (face[corner] == id) return from.texel_uv[from_corners[corner]];
        return Eigen::Vector2d::Zero();  // not reached: a face's pieces use its corners and its cuts
      }
      const CutPoint& cut = clipper.cuts()[id - tile_vertices];
      return (1 - cut.t) * self(self, cut.a) + cut.t * self(self, cut.b);
    };
    Chart& chart = out.charts[new_chart[c]];
    std::array<std::uint32_t, 3> corners{};
    for (int corner = 0; corner < 3; ++corner) {
      const std::uint32_t id = triangles[k][corner];
      auto [it, inserted] = chart_vertex[new_chart[c]].try_emplace(id, static_cast<std::uint32_t>(chart.vertices.size()));
      if (inserted) {
        chart.vertices.push_back(index[id]);
        chart.texel_uv.push_back(texel(texel, id));
      }
      corners[corner] = it->second;
    }
    chart.faces.push_back(k);
    chart.corners.push_back(corners);
  }
  // Chart vertices ascending, as charting leaves them.
  for (Chart& chart : out.charts) {
    std::vector<std::uint32_t> order(chart.vertices.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return chart.vertices[a] < chart.vertices[b]; });
    std::vector<std::uint32_t> rank(order.size());
    std::vector<std::uint32_t> vertices(order.size());
    std::vector<Eigen::Vector2d> uv(order.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) {
      rank[order[i]] = i;
      vertices[i] = chart.vertices[order[i]];
      uv[i] = chart.texel_uv[order[i]];
    }
    for (auto& corners : chart.corners)
      for (auto& v : corners) v = rank[v];
    chart.vertices = std::move(vertices);
    chart.texel_uv = std::move(uv);
  }
  index_faces(out);
  std::erase_if(out.groups, [](const MaterialGroup& g) { return g.faces.empty(); });
  return out;
}

}  // namespace utx::nodes::bake
