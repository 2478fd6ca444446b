#pragma once
// Triangle rasterisation over texel centres with a fill rule that hands a texel lying exactly on
// an edge shared by two triangles to exactly one of them, whatever their orientations: the edge
// function is evaluated in a canonical vertex order (so both triangles compute the same value,
// with opposite signs only through their side), and a tie goes to the triangle on the canonical
// positive side.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace utx::nodes {

inline double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

inline double canonical_edge(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  const bool a_first = a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  return a_first ? orient(a, b, p) : -orient(b, a, p);
}

// Calls fn(i, j, wa, wb, wc) for every texel (i, j) of a width x height grid whose centre
// (i + 0.5, j + 0.5) lies inside triangle abc; w* are the centre's barycentric weights. Returns
// the number of texels visited. Degenerate or non-finite triangles cover nothing.
template <class Fn>
long rasterize_triangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, int width,
                        int height, Fn&& fn) {
  const double area_a = canonical_edge(b, c, a);  // a's side of edge bc
  const double area_b = canonical_edge(c, a, b);
  const double area_c = canonical_edge(a, b, c);
  if (!(std::isfinite(area_a) && std::isfinite(area_b) && std::isfinite(area_c))) return 0;
  if (area_a == 0 || area_b == 0 || area_c == 0) return 0;
  const double min_x = std::min({a.x(), b.x(), c.x()}), max_x = std::max({a.x(), b.x(), c.x()});
  const double min_y = std::min({a.y(), b.y(), c.y()}), max_y = std::max({a.y(), b.y(), c.y()});
  const int i0 = std::max(0, static_cast<int>(std::floor(min_x - 0.5)));
  const int i1 = std::min(width - 1, static_cast<int>(std::ceil(max_x - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::floor(min_y - 0.5)));
  const int j1 = std::min(height - 1, static_cast<int>(std::ceil(max_y - 0.5)));
  const auto inside = [](double e, double side) { return side > 0 ? e >= 0 : e < 0; };
  long visited = 0;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const Eigen::Vector2d p(i + 0.5, j + 0.5);
      const double ea = canonical_edge(b, c, p);
      if (!inside(ea, area_a)) continue;
      const double eb = canonical_edge(c, a, p);
      if (!inside(eb, area_b)) continue;
      const double ec = canonical_edge(a, b, p);
      if (!inside(ec, area_c)) continue;
      fn(i, j, ea / area_a, eb / area_b, ec / area_c);
      ++visited;
    }
  }
  return visited;
}

// The texel of a width x height grid under the triangle's centroid (clamped to the grid): the one
// texel a triangle too small to hold a texel centre is given.
inline Eigen::Vector2i centroid_texel(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                                      int width, int height) {
  const Eigen::Vector2d centroid = (a + b + c) / 3.0;
  return {std::clamp(static_cast<int>(std::floor(centroid.x())), 0, width - 1),
          std::clamp(static_cast<int>(std::floor(centroid.y())), 0, height - 1)};
}

}  // namespace utx::nodes
