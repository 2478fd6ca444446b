#include "nodes/tileset/finer_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <tbb/parallel_for.h>

#include "scene/srgb8_to_linear.h"

namespace utx::nodes::tileset {
namespace {

// The grid holds at most this many cells per face, whatever the shape of the tile.
constexpr double kMaxCellsPerFace = 4.0;

struct Nearest {
  Eigen::Vector3f point;
  float wa, wb, wc;  // barycentric weights of the corners
};

// The point of triangle abc nearest to p (the classic region test over the triangle's Voronoi
// regions: vertices, edges, interior).
Nearest nearest_on_triangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                            const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, 1, 0, 0};
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, 0, 1, 0};
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const float v = d1 / (d1 - d3);
    return {a + v * ab, 1 - v, v, 0};
  }
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, 0, 0, 1};
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const float w = d2 / (d2 - d6);
    return {a + w * ac, 1 - w, 0, w};
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), 0, 1 - w, w};
  }
  const float sum = va + vb + vc;
  if (!(sum > 0)) return {a, 1, 0, 0};  // degenerate: any corner is as near as the face gets
  const float v = vb / sum, w = vc / sum;
  return {a + v * ab + w * ac, 1 - v - w, v, w};
}

}  // namespace

FinerSurface::FinerSurface(const LodMesh& mesh, const std::vector<std::size_t>& primitives) {
  std::set<int> used_pages;
  double area = 0;
  Eigen::AlignedBox3f bounds;
  for (const std::size_t index : primitives) {
    const LodPrimitive& p = mesh.primitives.at(index);
    const bool textured = p.page >= 0 && !p.texcoords.empty();
    if (textured) used_pages.insert(p.page);
    for (std::size_t f = 0; f + 2 < p.indices.size(); f += 3) {
      Face face;
      for (int k = 0; k < 3; ++k) {
        face.corner[k] = p.positions[p.indices[f + k]];
        face.uv[k] = textured ? p.texcoords[p.indices[f + k]] : Eigen::Vector2f::Zero();
        bounds.extend(face.corner[k]);
      }
      face.page = textured ? p.page : -1;
      for (const auto& v : face.corner) face.box.extend(v);
      const Eigen::Vector3f n = (face.corner[1] - face.corner[0]).cross(face.corner[2] - face.corner[0]);
      area += 0.5 * n.norm();
      face.normal = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::Zero();
      faces_.push_back(face);
    }
  }
  pages_.resize(mesh.pages.size());
  const std::vector<int> pages(used_pages.begin(), used_pages.end());
  tbb::parallel_for(std::size_t{0}, pages.size(), [&](std::size_t i) {
    const auto page = static_cast<std::size_t>(pages[i]);
    if (page < mesh.halved_pages.size() && !mesh.halved_pages[page].srgb8.empty()) pages_[page] = mesh.halved_pages[page];
    else pages_[page] = halved(decode_page(mesh.pages.at(page)));
  });
  if (faces_.empty()) return;

  // Cells about twice a face's size, fewer where the tile's box is mostly empty space.
  const Eigen::Vector3f extent = (bounds.max() - bounds.min()).cwiseMax(1e-6f);
  double cell = 2.0 * std::sqrt(std::max(area, 1e-12) / static_cast<double>(faces_.size()));
  const double volume = static_cast<double>(extent.x()) * extent.y() * extent.z();
  cell = std::max(cell, std::cbrt(volume / (kMaxCellsPerFace * static_cast<double>(faces_.size()))));
  for (int k = 0; k < 3; ++k)  // never more cells along an axis than faces
    cell = std::max(cell, static_cast<double>(extent[k]) / static_cast<double>(faces_.size()));
  cell_ = static_cast<float>(cell);
  origin_ = bounds.min();
  for (int k = 0; k < 3; ++k) cells_[k] = static_cast<int>(std::floor(extent[k] / cell_)) + 1;
  const std::size_t cell_count = static_cast<std::size_t>(cells_.x()) * cells_.y() * cells_.z();
  cell_start_.assign(cell_count + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
      cell_faces_.resize(cell_start_[cell_count]);
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const Eigen::Vector3i lo = cell_of(faces_[f].box.min()), hi = cell_of(faces_[f].box.max());
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int x = lo.x(); x <= hi.x(); ++x) {
            const std::size_t c = (static_cast<std::size_t>(z) * cells_.y() + y) * cells_.x() + x;
            if (pass == 0) ++cell_start_[c + 1];
            else cell_faces_[fill[c]++] = static_cast<std::uint32_t>(f);
          }
    }
  }
}

void FinerSurface::faces_near(const Eigen::AlignedBox3f& box, float margin, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (faces_.empty()) return;
  const Eigen::AlignedBox3f reach(box.min() - Eigen::Vector3f::Constant(margin), box.max() + Eigen::Vector3f::Constant(margin));
  const Eigen::Vector3i lo = cell_of(reach.min()), hi = cell_of(reach.max());
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const std::size_t c = (static_cast<std::size_t>(z) * cells_.y() + y) * cells_.x() + x;
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const Face& face = faces_[cell_faces_[k]];
          if (!face.box.intersects(reach)) continue;
          // A face lies in every cell its box meets: it is reported from the first of those the
          // query visits, so once without sorting.
          const Eigen::Vector3i first = cell_of(face.box.min()).cwiseMax(lo);
          if (x != first.x() || y != first.y() || z != first.z())
            continue;
          out.push_back(cell_faces_[k]);
        }
      }
}

Eigen::Vector3i FinerSurface::cell_of(const Eigen::Vector3f& p) const {
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<int>(std::floor((p[k] - origin_[k]) / cell_)), 0, cells_[k] - 1);
  return c;
}

Eigen::Vector3f FinerSurface::page_colour(int page, const Eigen::Vector2f& uv) const {
  const DecodedPage& image = pages_[static_cast<std::size_t>(page)];
  const std::array<float, 256>& linear = scene::srgb8_to_linear_table();
  const float x = std::clamp(uv.x() * static_cast<float>(image.width) - 0.5f, 0.0f, static_cast<float>(image.width - 1));
  const float y = std::clamp(uv.y() * static_cast<float>(image.height) - 0.5f, 0.0f, static_cast<float>(image.height - 1));
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  const auto texel = [&](int i, int j) {
    const std::uint8_t* t = &image.srgb8[(static_cast<std::size_t>(j) * image.width + i) * 3];
    return Eigen::Vector3f(linear[t[0]], linear[t[1]], linear[t[2]]);
  };
  return (1 - fy) * ((1 - fx) * texel(x0, y0) + fx * texel(x1, y0)) + fy * ((1 - fx) * texel(x0, y1) + fx * texel(x1, y1));
}

Eigen::Vector3f FinerSurface::colour_on(std::uint32_t f, float wa, float wb, float wc) const {
  const Face& face = faces_[f];
  if (face.page < 0) return Eigen::Vector3f::Constant(static_cast<float>(kUntexturedLinear));
  return page_colour(face.page, wa * face.uv[0] + wb * face.uv[1] + wc * face.uv[2]);
}

FinerSurface::Colour FinerSurface::colour_near(const Eigen::Vector3f& point, const Eigen::Vector3f& normal,
                                               const std::vector<std::uint32_t>& candidates, std::size_t& hint) const {
  float best_front = std::numeric_limits<float>::infinity(), best_any = best_front;
  std::size_t front = 0, any = 0;
  Nearest front_at{}, any_at{};
  const auto consider = [&](std::size_t slot) {
    const Face& face = faces_[candidates[slot]];
    // No point of the face is nearer than its box: most candidates end here.
    const float box_distance = face.box.squaredExteriorDistance(point);
    const bool faces_along = face.normal.dot(normal) > 0;
    if (box_distance >= (faces_along ? best_front : best_any)) return;
    const Nearest q = nearest_on_triangle(point, face.corner[0], face.corner[1], face.corner[2]);
    const float d = (q.point - point).squaredNorm();
    // Ties go to the earlier candidate, whichever was tried first.
    const auto better = [&](float d_best, std::size_t best) { return d < d_best || (d == d_best && slot < best); };
    if (faces_along && better(best_front, front)) {
      best_front = d;
      front = slot;
      front_at = q;
    }
    if (better(best_any, any)) {
      best_any = d;
      any = slot;
      any_at = q;
    }
  };
  if (hint < candidates.size()) consider(hint);
  for (std::size_t slot = 0; slot < candidates.size(); ++slot)
    if (slot != hint) consider(slot);
  const bool has_front = std::isfinite(best_front);
  hint = has_front ? front : any;
  const Nearest& at = has_front ? front_at : any_at;
  Colour out;
  out.distance = std::sqrt(has_front ? best_front : best_any);
  out.linear = colour_on(candidates[hint], at.wa, at.wb, at.wc);
  return out;
}

}  // namespace utx::nodes::tileset
