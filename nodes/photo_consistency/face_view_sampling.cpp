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

void sample_one_view(const scene::View& view, const scene::ImageStore& images, const scene::TriangleMesh& mesh,
                     const EntriesByView& groups, std::size_t v, FaceViewSamples& out,
                     std::atomic<std::size_t>& pixels_read) {
  const std::size_t begin = groups.view_offsets[v];
  const std::size_t end = groups.view_offsets[v + 1];
  const scene::Camera& camera = view.camera;

  std::vector<ProjectedTriangle> triangles(end - begin);
  std::vector<std::uint8_t> projected(end - begin, 0);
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

  // One pixel of margin so that the Sobel kernel sees real neighbours.
  // Clamped as floats first: a vertex close to the camera plane projects arbitrarily far away.
  auto to_pixel = [](float value, int size) {
    return static_cast<int>(std::clamp(value, 0.0f, static_cast<float>(size)));
  };
  scene::PixelRect rect;
  rect.x0 = to_pixel(std::floor(bounds.min().x()) - 1, camera.width());
  rect.y0 = to_pixel(std::floor(bounds.min().y()) - 1, camera.height());
  rect.x1 = to_pixel(std::ceil(bounds.max().x()) + 1, camera.width());
  rect.y1 = to_pixel(std::ceil(bounds.max().y()) + 1, camera.height());
  if (rect.empty()) return;
  const scene::ImageRegion region = images.read_rgb(view.image_path, rect);
  pixels_read += static_cast<std::size_t>(region.rect().width()) * region.rect().height();
  const GradientImage gradient(region);
  const scene::PixelRect& clip = region.rect();

  for (std::size_t k = begin; k < end; ++k) {
    if (!projected[k - begin]) continue;
    const std::size_t e = groups.entry_of[k];
    const ProjectedTriangle& tri = triangles[k - begin];
    const float area = tri.area();
    out.projected_area[e] = area;
    double gradient_sum = 0;
    Eigen::Vector3d color_sum = Eigen::Vector3d::Zero();
    std::size_t covered = 0;
    if (area >= 1.0f) {
      for_each_covered_pixel(tri, clip, [&](int x, int y) {
        gradient_sum += gradient.at(x, y);
        color_sum += region.rgb(x, y).cast<double>();
        ++covered;
      });
    }
    if (covered > 0) {
      out.gradient_integral[e] = static_cast<float>(gradient_sum);
      out.mean_color[e] = (color_sum / static_cast<double>(covered)).cast<float>();
      out.usable[e] = 1;
      continue;
    }
    // Smaller than a pixel (or no pixel centre inside): the pixel under the centroid, weighted by
    // the projected area (seed 001 §3.2.3).
    const Eigen::Vector2f centroid = tri.centroid();
    const int x = static_cast<int>(std::floor(centroid.x()));
    const int y = static_cast<int>(std::floor(centroid.y()));
    if (!region.contains_pixel(x, y)) continue;
    out.gradient_integral[e] = gradient.at(x, y) * std::min(area, 1.0f);
    out.mean_color[e] = region.rgb(x, y);
    out.usable[e] = 1;
  }
}

}  // namespace

FaceViewSamples sample_face_views(const SceneContext& scene, const scene::TriangleMesh& mesh,
                                  const Candidates& candidates, const std::function<void()>& check_cancelled) {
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
    if (check_cancelled) check_cancelled();
    const std::size_t v = active_views[i];
    sample_one_view(views[v], *scene.images, mesh, groups, v, out, pixels_read);
  });
  out.pixels_read = pixels_read.load();
  return out;
}

}  // namespace utx::nodes
