#include "nodes/photo_consistency/face_view_sampling.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include "nodes/photo_consistency/gradient_image.h"
#include "nodes/photo_consistency/projected_triangle.h"

namespace utx::nodes {
namespace {

// Candidate entries grouped by view: entry indices of view v are
// entry_of[view_offsets[v] .. view_offsets[v+1]), ascending.
struct EntriesByView {
  std::vector<std::size_t> view_offsets;
  std::vector<std::uint32_t> entry_face;
  std::vector<std::size_t> entry_of;
};

EntriesByView group_by_view(const Candidates& candidates, std::size_t num_views) {
  EntriesByView g;
  g.view_offsets.assign(num_views + 1, 0);
  g.entry_face.resize(candidates.entries.size());
  for (std::size_t f = 0; f < candidates.num_faces(); ++f)
    for (std::size_t e = candidates.face_offsets[f]; e < candidates.face_offsets[f + 1]; ++e) {
      const std::uint32_t v = candidates.entries[e].view;
      if (v >= num_views)
        throw std::invalid_argument("candidates: face " + std::to_string(f) + " names view " + std::to_string(v) +
                                    " but the scene has " + std::to_string(num_views) + " views");
      ++g.view_offsets[v + 1];
      g.entry_face[e] = static_cast<std::uint32_t>(f);
    }
  for (std::size_t v = 0; v < num_views; ++v) g.view_offsets[v + 1] += g.view_offsets[v];
  g.entry_of.resize(candidates.entries.size());
  std::vector<std::size_t> cursor(g.view_offsets.begin(), g.view_offsets.end() - 1);
  for (std::size_t e = 0; e < candidates.entries.size(); ++e) g.entry_of[cursor[candidates.entries[e].view]++] = e;
  return g;
}

// Rows of the photo read (and rasterised) at a time. A view's faces are visited band by band, in
// row order, so each face's pixels are summed in the same order as with one whole-region read.
constexpr int kBandRows = 64;

// Clamped as floats first: a vertex close to the camera plane projects arbitrarily far away.
int to_pixel(float value, int lo, int hi) {
  return static_cast<int>(std::clamp(value, static_cast<float>(lo), static_cast<float>(hi)));
}

struct FaceAccumulator {
  double gradient_sum = 0;
  Eigen::Vector3d color_sum = Eigen::Vector3d::Zero();
  std::size_t covered = 0;
  // The pixel under the centroid, for faces that cover no pixel centre.
  float centroid_gradient = 0;
  Eigen::Vector3f centroid_color = Eigen::Vector3f::Zero();
  bool centroid_inside = false;
};

void sample_one_view(const scene::View& view, const scene::ImageStore& images, const scene::TriangleMesh& mesh,
                     const EntriesByView& groups, std::size_t v, FaceViewSamples& out,
                     std::atomic<std::size_t>& pixels_read) {
  const std::size_t begin = groups.view_offsets[v];
  const std::size_t end = groups.view_offsets[v + 1];
  const std::size_t count = end - begin;
  const scene::Camera& camera = view.camera;

  std::vector<ProjectedTriangle> triangles(count);
  std::vector<std::uint8_t> projected(count, 0);
  Eigen::AlignedBox2f bounds;
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t e = groups.entry_of[k];
    const scene::Face& face = mesh.faces[groups.entry_face[e]];
    ProjectedTriangle& tri = triangles[k - begin];
    bool ok = true;
    for (int c = 0; c < 3 && ok; ++c) {
      Eigen::Vector2d pixel;
      ok = camera.project(mesh.vertices[face[c]].cast<double>(), pixel) && pixel.allFinite();
      tri.corners[c] = pixel.cast<float>();
    }
    if (!ok) continue;
    projected[k - begin] = 1;
    for (const auto& corner : tri.corners) bounds.extend(corner);
  }
  if (bounds.isEmpty()) return;

  // The tile's rectangle in the photo, with one pixel of margin, clipped to the photo: the
  // rasteriser's clip (as ImageStore::read_rgb clips). Only the bands of it that faces reach are read.
  scene::PixelRect rect;
  rect.x0 = to_pixel(std::floor(bounds.min().x()) - 1, 0, camera.width());
  rect.y0 = to_pixel(std::floor(bounds.min().y()) - 1, 0, camera.height());
  rect.x1 = to_pixel(std::ceil(bounds.max().x()) + 1, 0, camera.width());
  rect.y1 = to_pixel(std::ceil(bounds.max().y()) + 1, 0, camera.height());
  if (rect.empty()) return;
  const scene::ImageInfo info = images.info(view.image_path);
  scene::PixelRect clip;
  clip.x0 = std::clamp(rect.x0, 0, info.width);
  clip.x1 = std::clamp(rect.x1, clip.x0, info.width);
  clip.y0 = std::clamp(rect.y0, 0, info.height);
  clip.y1 = std::clamp(rect.y1, clip.y0, info.height);
  auto inside_clip = [&](int x, int y) { return x >= clip.x0 && y >= clip.y0 && x < clip.x1 && y < clip.y1; };

  // Per face: the rows it needs (covered pixel centres, and the centroid's pixel) and the columns
  // of its Sobel neighbourhood; then the faces of each band (ascending, CSR).
  // Columns get two pixels of margin: a needed pixel's neighbours are then either inside the band's
  // read or outside `clip`, where both clamp alike, so values equal a whole-region computation.
  const int num_bands = clip.empty() ? 0 : (clip.height() + kBandRows - 1) / kBandRows;
  std::vector<FaceAccumulator> acc(count);
  std::vector<int> row_lo(count, 0), row_hi(count, 0), col_lo(count, 0), col_hi(count, 0);
  std::vector<std::size_t> band_offsets(static_cast<std::size_t>(num_bands) + 1, 0);
  for (std::size_t i = 0; i < count && num_bands > 0; ++i) {
    if (!projected[i]) continue;
    const ProjectedTriangle& tri = triangles[i];
    const auto& c = tri.corners;
    int lo = clip.y1, hi = clip.y0;
    if (tri.area() >= 1.0f) {
      lo = first_centre_at_or_after(std::min({c[0].y(), c[1].y(), c[2].y()}), clip.y0, clip.y1);
      hi = first_centre_at_or_after(std::max({c[0].y(), c[1].y(), c[2].y()}), clip.y0, clip.y1);
    }
    const Eigen::Vector2f centroid = tri.centroid();
    const int cx = static_cast<int>(std::floor(centroid.x()));
    const int cy = static_cast<int>(std::floor(centroid.y()));
    acc[i].centroid_inside = inside_clip(cx, cy);
    if (acc[i].centroid_inside) {
      lo = std::min(lo, cy);
      hi = std::max(hi, cy + 1);
    }
    if (hi <= lo) continue;
    row_lo[i] = lo;
    row_hi[i] = hi;
    col_lo[i] = to_pixel(std::floor(std::min({c[0].x(), c[1].x(), c[2].x()})) - 2, clip.x0, clip.x1);
    col_hi[i] = to_pixel(std::ceil(std::max({c[0].x(), c[1].x(), c[2].x()})) + 2, clip.x0, clip.x1);
    for (int b = (lo - clip.y0) / kBandRows; b <= (hi - 1 - clip.y0) / kBandRows; ++b) ++band_offsets[b + 1];
  }
  for (int b = 0; b < num_bands; ++b) band_offsets[b + 1] += band_offsets[b];
  std::vector<std::uint32_t> band_faces(band_offsets.back());
  {
    std::vector<std::size_t> cursor(band_offsets.begin(), band_offsets.end() - 1);
    for (std::size_t i = 0; i < count; ++i) {
      if (row_hi[i] <= row_lo[i]) continue;
      for (int b = (row_lo[i] - clip.y0) / kBandRows; b <= (row_hi[i] - 1 - clip.y0) / kBandRows; ++b)
        band_faces[cursor[b]++] = static_cast<std::uint32_t>(i);
    }
  }

  std::vector<float> luminance;
  std::size_t read = 0;
  for (int b = 0; b < num_bands; ++b) {
    if (band_offsets[b + 1] == band_offsets[b]) continue;
    const scene::PixelRect band{clip.x0, clip.y0 + b * kBandRows, clip.x1, std::min(clip.y1, clip.y0 + (b + 1) * kBandRows)};
    scene::PixelRect want{clip.x1, std::max(clip.y0, band.y0 - 1), clip.x0, std::min(clip.y1, band.y1 + 1)};
    for (std::size_t j = band_offsets[b]; j < band_offsets[b + 1]; ++j) {
      want.x0 = std::min(want.x0, col_lo[band_faces[j]]);
      want.x1 = std::max(want.x1, col_hi[band_faces[j]]);
    }
    if (want.empty()) continue;
    const scene::ImageRegion region = images.read_rgb(view.image_path, want);
    const scene::PixelRect& r = region.rect();
    const int w = r.width(), h = r.height();
    read += static_cast<std::size_t>(w) * h;
    luminance.resize(static_cast<std::size_t>(w) * h);
    const float* rgb = region.data().data();
    for (std::size_t p = 0; p < luminance.size(); ++p) luminance[p] = luminance_of(rgb + 3 * p);
    auto gradient_at = [&](int x, int y) { return sobel_magnitude(luminance.data(), w, h, x - r.x0, y - r.y0); };

    for (std::size_t j = band_offsets[b]; j < band_offsets[b + 1]; ++j) {
      const std::uint32_t i = band_faces[j];
      const ProjectedTriangle& tri = triangles[i];
      FaceAccumulator& a = acc[i];
      if (tri.area() >= 1.0f) {
        for_each_covered_pixel(tri, band, [&](int x, int y) {
          a.gradient_sum += gradient_at(x, y);
          a.color_sum += region.rgb(x, y).cast<double>();
          ++a.covered;
        });
      }
      if (a.centroid_inside) {
        const Eigen::Vector2f centroid = tri.centroid();
        const int x = static_cast<int>(std::floor(centroid.x()));
        const int y = static_cast<int>(std::floor(centroid.y()));
        if (y >= band.y0 && y < band.y1) {
          a.centroid_gradient = gradient_at(x, y);
          a.centroid_color = region.rgb(x, y);
        }
      }
    }
  }
  pixels_read += read;

  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = k - begin;
    if (!projected[i]) continue;
    const std::size_t e = groups.entry_of[k];
    const float area = triangles[i].area();
    const FaceAccumulator& a = acc[i];
    out.projected_area[e] = area;
    if (a.covered > 0) {
      out.gradient_integral[e] = static_cast<float>(a.gradient_sum);
      out.mean_color[e] = (a.color_sum / static_cast<double>(a.covered)).cast<float>();
      out.usable[e] = 1;
      continue;
    }
    // Smaller than a pixel (or no pixel centre inside): the pixel under the centroid, weighted by
    // the projected area (seed 001 §3.2.3).
    if (!a.centroid_inside) continue;
    out.gradient_integral[e] = a.centroid_gradient * std::min(area, 1.0f);
    out.mean_color[e] = a.centroid_color;
    out.usable[e] = 1;
  }
}

}  // namespace

FaceViewSamples sample_face_views(const SceneContext& scene, const scene::TriangleMesh& mesh,
                                  const Candidates& candidates, const graph::Interrupter& interrupter) {
  if (candidates.num_faces() != mesh.num_faces())
    throw std::invalid_argument("candidates cover " + std::to_string(candidates.num_faces()) +
                                " faces but the tile mesh has " + std::to_string(mesh.num_faces()));
  const auto& views = scene.scene->views;
  const EntriesByView groups = group_by_view(candidates, views.size());

  FaceViewSamples out;
  const std::size_t n = candidates.entries.size();
  out.projected_area.assign(n, 0.0f);
  out.gradient_integral.assign(n, 0.0f);
  out.mean_color.assign(n, Eigen::Vector3f::Zero());
  out.usable.assign(n, 0);

  std::vector<std::size_t> active_views;
  for (std::size_t v = 0; v < views.size(); ++v)
    if (groups.view_offsets[v + 1] > groups.view_offsets[v]) active_views.push_back(v);

  std::atomic<std::size_t> pixels_read{0};
  // Each view writes only its own entries: the result does not depend on the schedule.
  tbb::parallel_for(std::size_t{0}, active_views.size(), [&](std::size_t i) {
    interrupter.check_cancelled();
    const std::size_t v = active_views[i];
    sample_one_view(views[v], *scene.images, mesh, groups, v, out, pixels_read);
  });
  out.pixels_read = pixels_read.load();
  return out;
}

}  // namespace utx::nodes
