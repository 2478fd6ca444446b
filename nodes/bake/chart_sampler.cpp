#include "nodes/bake/chart_sampler.h"

#include <algorithm>
#include <cmath>

#include "nodes/bake/chart_footprint.h"
#include "scene/image_write.h"

namespace utx::nodes::bake {

scene::PixelRect chart_photo_rect(const Chart& chart, int image_width, int image_height) {
  // One pixel of margin for the bilinear footprint.
  scene::PixelRect rect;
  rect.x0 = static_cast<int>(std::floor(chart.origin.x() / chart.scale)) - 1;
  rect.y0 = static_cast<int>(std::floor(chart.origin.y() / chart.scale)) - 1;
  rect.x1 = static_cast<int>(std::ceil((chart.origin.x() + chart.width) / chart.scale)) + 1;
  rect.y1 = static_cast<int>(std::ceil((chart.origin.y() + chart.height) / chart.scale)) + 1;
  rect.x0 = std::clamp(rect.x0, 0, image_width - 1);
  rect.y0 = std::clamp(rect.y0, 0, image_height - 1);
  rect.x1 = std::clamp(rect.x1, rect.x0 + 1, image_width);
  rect.y1 = std::clamp(rect.y1, rect.y0 + 1, image_height);
  return rect;
}

namespace {

// Whether a padding texel beyond face k of the chart may take the photo: the face's edge it lies
// beyond is the one opposite the corner of smallest barycentric weight at the texel's centre.
bool photo_beyond(const Chart& chart, std::size_t k, const std::vector<std::uint8_t>& photo_edges, int i, int j) {
  const std::uint8_t edges = photo_edges[chart.faces[k]];
  if (edges == 0 || edges == 7) return edges == 7;
  const auto& c = chart.corners[k];
  const Eigen::Vector2d& a = chart.texel_uv[c[0]];
  const Eigen::Vector2d& b = chart.texel_uv[c[1]];
  const Eigen::Vector2d& d = chart.texel_uv[c[2]];
  const Eigen::Vector2d p(i + 0.5, j + 0.5);
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double area = cross(b - a, d - a);
  if (!(std::abs(area) > 0)) return false;  // a sliver: no side to tell; its edge colour is safe
  const double weight[3] = {cross(b - p, d - p) / area, cross(d - p, a - p) / area, cross(a - p, b - p) / area};
  int smallest = 0;
  for (int m = 1; m < 3; ++m)
    if (weight[m] < weight[smallest]) smallest = m;
  return (edges >> ((smallest + 1) % 3)) & 1;  // edge (corner e, corner e + 1) is opposite corner e + 2
}

}  // namespace

std::size_t bake_chart(const Chart& chart, const scene::ImageRegion& photo, const std::vector<Eigen::Vector3f>& adjustment,
                       AdjustmentModel model, int padding, const std::vector<std::uint8_t>& photo_edges, PageImage& page) {
  const int w = chart.width, h = chart.height;
  const std::size_t texels = static_cast<std::size_t>(w) * h;
  std::vector<float> colour(texels * 3, 0.0f);
  std::vector<Eigen::Vector3f> adjust_at(texels, Eigen::Vector3f::Zero());
  std::vector<std::uint32_t> face_at(texels, 0);  // chart face of a filled texel, or of the one it pads

  const double inverse_scale = 1.0 / chart.scale;
  auto photo_colour = [&](int i, int j, const Eigen::Vector3f& adjust) {
    const double px = (i + 0.5 + chart.origin.x()) * inverse_scale, py = (j + 0.5 + chart.origin.y()) * inverse_scale;
    const Eigen::Vector3f value = apply_adjustment(photo.bilinear(px, py), adjust, model).cwiseMax(0.0f).cwiseMin(1.0f);
    float* out = &colour[(static_cast<std::size_t>(j) * w + i) * 3];
    out[0] = value.x();
    out[1] = value.y();
    out[2] = value.z();
  };
  std::vector<std::uint8_t> filled =
      visit_covered_texels(chart, [&](int i, int j, std::size_t k, double wa, double wb, double wc) {
        const auto& c = chart.corners[k];
        const Eigen::Vector3f adjust = static_cast<float>(wa) * adjustment[c[0]] + static_cast<float>(wb) * adjustment[c[1]] +
                                       static_cast<float>(wc) * adjustment[c[2]];
        adjust_at[static_cast<std::size_t>(j) * w + i] = adjust;
        face_at[static_cast<std::size_t>(j) * w + i] = static_cast<std::uint32_t>(k);
        photo_colour(i, j, adjust);
      });
  std::size_t covered = 0;
  for (const std::uint8_t f : filled) covered += f;

  // Padding: each round, an empty texel next to filled ones takes the mean of their colour
  // adjustments (decided from the previous round only, so the result does not depend on the scan
  // order) and the photo's colour under it, which the chart's scale and offset give for every
  // texel. Filtering across a chart's edge then reads what the photo shows there: where a patch
  // was cut into two charts of one photo, both sides continue each other as in one chart, which
  // repeating the edge texels' colour did not. Beyond an open edge of the surface the texel takes
  // the mean colour of those neighbours instead (padding_edges.h); the face it pads is that of its
  // first filled neighbour in scan order. Only the rows and columns next to what is filled can
  // change, so each round scans the filled box grown by one.
  int box_i0 = w, box_i1 = -1, box_j0 = h, box_j1 = -1;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      if (filled[static_cast<std::size_t>(j) * w + i]) {
        box_i0 = std::min(box_i0, i);
        box_i1 = std::max(box_i1, i);
        box_j0 = std::min(box_j0, j);
        box_j1 = std::max(box_j1, j);
      }
  std::vector<std::uint8_t> next = filled;
  for (int round = 0; round < padding && box_i1 >= 0; ++round) {
    bool changed = false;
    box_i0 = std::max(0, box_i0 - 1);
    box_j0 = std::max(0, box_j0 - 1);
    box_i1 = std::min(w - 1, box_i1 + 1);
    box_j1 = std::min(h - 1, box_j1 + 1);
    for (int j = box_j0; j <= box_j1; ++j) {
      for (int i = box_i0; i <= box_i1; ++i) {
        const std::size_t t = static_cast<std::size_t>(j) * w + i;
        if (filled[t]) continue;
        Eigen::Vector3f adjust_sum = Eigen::Vector3f::Zero(), colour_sum = Eigen::Vector3f::Zero();
        int n = 0;
        for (int y = std::max(0, j - 1); y <= std::min(h - 1, j + 1); ++y) {
          for (int x = std::max(0, i - 1); x <= std::min(w - 1, i + 1); ++x) {
            const std::size_t u = static_cast<std::size_t>(y) * w + x;
            if (!filled[u]) continue;
            if (n == 0) face_at[t] = face_at[u];
            adjust_sum += adjust_at[u];
            colour_sum += Eigen::Vector3f(colour[3 * u], colour[3 * u + 1], colour[3 * u + 2]);
            ++n;
          }
        }
        if (n == 0) continue;
        adjust_at[t] = adjust_sum / static_cast<float>(n);
        if (photo_beyond(chart, face_at[t], photo_edges, i, j)) {
          photo_colour(i, j, adjust_at[t]);
        } else {
          const Eigen::Vector3f edge_colour = colour_sum / static_cast<float>(n);
          std::copy(edge_colour.data(), edge_colour.data() + 3, &colour[3 * t]);
        }
        next[t] = 1;
        changed = true;
      }
    }
    filled = next;
    if (!changed) break;
  }

  // Only the filled texels are written: the rest of the rectangle may belong to other charts.
  for (int j = 0; j < h; ++j) {
    const std::size_t row_start = static_cast<std::size_t>(chart.y + j) * page.width + chart.x;
    std::uint8_t* row = &page.srgb8[row_start * 3];
    for (int i = 0; i < w; ++i) {
      const std::size_t t = static_cast<std::size_t>(j) * w + i;
      if (!filled[t]) continue;
      if (!page.written.empty()) page.written[row_start + i] = 1;
      row[3 * i + 0] = scene::srgb8_from_linear(colour[3 * t]);
      row[3 * i + 1] = scene::srgb8_from_linear(colour[3 * t + 1]);
      row[3 * i + 2] = scene::srgb8_from_linear(colour[3 * t + 2]);
    }
  }
  return covered;
}

}  // namespace utx::nodes::bake
