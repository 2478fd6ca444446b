#include "nodes/tileset/axis_charts.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include "nodes/common/triangle_raster.h"

namespace utx::nodes::tileset {
namespace {

// Axis code 2k (+k) or 2k + 1 (−k) of the normal's largest component; a degenerate face gets +x.
int dominant_axis(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  const Eigen::Vector3f n = (b - a).cross(c - a);
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(n[i]) > std::abs(n[k])) k = i;
  return 2 * k + (n[k] < 0 ? 1 : 0);
}

Eigen::Vector2d project(const Eigen::Vector3f& p, int axis) {
  const int k = axis / 2;
  // Mirrored for the negative axis, so that both sides of a thin slab keep one handedness.
  const double u = p[(k + 1) % 3], v = p[(k + 2) % 3];
  return Eigen::Vector2d(axis % 2 == 0 ? u : -u, v);
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the smallest face is the root
  }
};

class ChartMaker {
 public:
  ChartMaker(const std::vector<Eigen::Vector3f>& positions, const std::vector<std::uint32_t>& indices,
             const AxisChartOptions& options)
      : positions_(positions), indices_(indices), options_(options), axis_(indices.size() / 3),
        local_index_(positions.size(), -1) {
    for (std::size_t f = 0; f < axis_.size(); ++f) axis_[f] = dominant_axis(corner(f, 0), corner(f, 1), corner(f, 2));
    for (std::size_t f = 0; f < axis_.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = indices_[3 * f + k], b = indices_[3 * f + (k + 1) % 3];
        edges_.emplace_back(std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(f));
      }
    std::sort(edges_.begin(), edges_.end());
  }

  std::vector<AxisChart> run() {
    std::vector<std::uint32_t> remaining(axis_.size());
    std::iota(remaining.begin(), remaining.end(), 0u);
    std::vector<AxisChart> charts;
    while (!remaining.empty()) {
      std::vector<std::uint32_t> rejected;
      for (const auto& component : components(remaining)) {
        AxisChart chart = make_chart(component, rejected);
        if (!chart.faces.empty()) charts.push_back(std::move(chart));
      }
      std::sort(rejected.begin(), rejected.end());
      remaining = std::move(rejected);
    }
    return charts;
  }

 private:
  const Eigen::Vector3f& corner(std::size_t f, int k) const { return positions_[indices_[3 * f + static_cast<std::size_t>(k)]]; }

  // Connected groups of `faces` (ascending) that share an edge and an axis, each ascending, in
  // the order of their smallest face.
  std::vector<std::vector<std::uint32_t>> components(const std::vector<std::uint32_t>& faces) const {
    std::vector<char> member(axis_.size(), 0);
    for (const auto f : faces) member[f] = 1;
    UnionFind sets(axis_.size());
    for (std::size_t i = 0; i < edges_.size();) {
      std::size_t j = i;
      while (j < edges_.size() && std::get<0>(edges_[j]) == std::get<0>(edges_[i]) &&
             std::get<1>(edges_[j]) == std::get<1>(edges_[i]))
        ++j;
      for (std::size_t a = i; a < j; ++a)
        for (std::size_t b = a + 1; b < j; ++b) {
          const std::uint32_t fa = std::get<2>(edges_[a]), fb = std::get<2>(edges_[b]);
          if (member[fa] && member[fb] && axis_[fa] == axis_[fb]) sets.join(fa, fb);
        }
      i = j;
    }
    std::vector<std::vector<std::uint32_t>> out;
    std::vector<std::int64_t> slot(axis_.size(), -1);
    for (const auto f : faces) {
      const std::uint32_t root = sets.find(f);
      if (slot[root] < 0) {
        slot[root] = static_cast<std::int64_t>(out.size());
        out.emplace_back();
      }
      out[static_cast<std::size_t>(slot[root])].push_back(f);
    }
    return out;
  }

  bool share_vertex(std::uint32_t f, std::uint32_t g) const {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (indices_[3 * f + a] == indices_[3 * g + b]) return true;
    return false;
  }

  // The chart of the faces of `component` that do not overlap one another; the others go to `rejected`.
  AxisChart make_chart(const std::vector<std::uint32_t>& component, std::vector<std::uint32_t>& rejected) const {
    const int axis = axis_[component.front()];
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
    for (const auto f : component)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d q = project(corner(f, k), axis);
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
    const int pad = options_.padding;
    double texel = options_.texel_size;
    const double room = static_cast<double>(options_.max_side - 2 * pad - 2);
    const double longest = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    if (longest / texel > room) texel = longest / room;
    const Eigen::Vector2d offset(std::floor(lo.x() / texel) - pad, std::floor(lo.y() / texel) - pad);
    const auto to_texels = [&](const Eigen::Vector3f& p) -> Eigen::Vector2d { return project(p, axis) / texel - offset; };
    const int width = static_cast<int>(std::ceil(hi.x() / texel - offset.x())) + pad + 1;
    const int height = static_cast<int>(std::ceil(hi.y() / texel - offset.y())) + pad + 1;

    // Per texel, the chart face (index into chart.faces) whose inside holds its centre.
    std::vector<std::int32_t> owner(static_cast<std::size_t>(width) * height, -1);
    std::vector<std::size_t> claimed;
    std::vector<std::uint32_t> without_texels;  // chart faces too small to hold a texel centre
    AxisChart chart;
    chart.width = width;
    chart.height = height;
    chart.texel_size = texel;
    chart.axis = axis;
    chart.offset = offset;
    for (const auto f : component) {
      claimed.clear();
      bool overlaps = false;
      rasterize_triangle(to_texels(corner(f, 0)), to_texels(corner(f, 1)), to_texels(corner(f, 2)), width, height,
                         [&](int i, int j, double, double, double) {
                           const std::size_t t = static_cast<std::size_t>(j) * width + i;
                           const std::int32_t o = owner[t];
                           if (o >= 0 && !share_vertex(chart.faces[static_cast<std::size_t>(o)], f)) overlaps = true;
                           claimed.push_back(t);
                         });
      if (overlaps) {
        rejected.push_back(f);
        continue;
      }
      const auto k = static_cast<std::int32_t>(chart.faces.size());
      for (const auto t : claimed)
        if (owner[t] < 0) owner[t] = k;
      if (claimed.empty()) without_texels.push_back(static_cast<std::uint32_t>(k));
      chart.faces.push_back(f);
    }
    // Vertices and texel positions of the faces kept.
    std::vector<std::int64_t>& local = local_index_;  // all -1 between charts
    for (const auto f : chart.faces) {
      std::array<std::uint32_t, 3> c{};
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = indices_[3 * f + k];
        if (local[v] < 0) {
          local[v] = static_cast<std::int64_t>(chart.vertices.size());
          chart.vertices.push_back(v);
          chart.texel_uv.push_back(to_texels(positions_[v]));
        }
        c[k] = static_cast<std::uint32_t>(local[v]);
      }
      chart.corners.push_back(c);
    }
    // A face too small for a texel centre still gets the texel under its centroid (when free).
    for (const std::uint32_t k : without_texels) {
      const auto& c = chart.corners[k];
      const Eigen::Vector2i texel = centroid_texel(chart.texel_uv[c[0]], chart.texel_uv[c[1]], chart.texel_uv[c[2]], width, height);
      std::int32_t& o = owner[static_cast<std::size_t>(texel.y()) * width + texel.x()];
      if (o < 0) o = static_cast<std::int32_t>(k);
    }
    chart.texel_face = std::move(owner);
    for (const auto v : chart.vertices) local[v] = -1;
    return chart;
  }

  const std::vector<Eigen::Vector3f>& positions_;
  const std::vector<std::uint32_t>& indices_;
  const AxisChartOptions& options_;
  std::vector<int> axis_;
  std::vector<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> edges_;  // (low, high vertex, face)
  // Per surface vertex, its index in the chart being made (-1: none); reset after each chart.
  mutable std::vector<std::int64_t> local_index_;
};

}  // namespace

Eigen::Vector2d AxisChart::texel_of(const Eigen::Vector3f& p) const { return project(p, axis) / texel_size - offset; }

std::vector<std::uint8_t> AxisChart::covered() const {
  std::vector<std::uint8_t> mask(texel_face.size());
  for (std::size_t t = 0; t < mask.size(); ++t) mask[t] = texel_face[t] >= 0 ? 1 : 0;
  return mask;
}

std::vector<AxisChart> make_axis_charts(const std::vector<Eigen::Vector3f>& positions,
                                        const std::vector<std::uint32_t>& indices, const AxisChartOptions& options) {
  if (!(options.texel_size > 0) || !std::isfinite(options.texel_size))
    throw std::invalid_argument("axis charts: the texel size must be a positive number");
  if (options.padding < 0 || options.max_side <= 2 * options.padding + 2)
    throw std::invalid_argument("axis charts: max_side must exceed twice the padding plus 2");
  return ChartMaker(positions, indices, options).run();
}

}  // namespace utx::nodes::tileset
