#include "nodes/vertex_adjust/global_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "nodes/common/window_sampler.h"

namespace utx::nodes {

namespace {

void check_candidates(const Candidates& candidates, const scene::TriangleMesh& mesh, std::size_t num_views) {
  if (candidates.num_vertices() != mesh.num_vertices())
    throw std::invalid_argument("candidates cover " + std::to_string(candidates.num_vertices()) +
                                " vertices but the tile mesh has " + std::to_string(mesh.num_vertices()));
  for (std::size_t i = 0; i < candidates.vertex_views.size(); ++i)
    if (candidates.vertex_views[i] >= num_views)
      throw std::invalid_argument("vertex candidate entry " + std::to_string(i) + " names view " +
                                  std::to_string(candidates.vertex_views[i]) + ", but the scene has " +
                                  std::to_string(num_views) + " views");
}

struct VertexView {
  std::uint32_t view, vertex;
  auto operator<=>(const VertexView&) const = default;
};

// The (view, vertex) windows the targets and the own-photo colours need, each once, in (view,
// vertex) order (the order sample_in_view_batches reads photos in), and for each candidate entry
// of a boundary vertex the index of its window. A tile with every vertex pinned has about twenty
// windows per vertex: bucketing them by view and indexing them directly replaces a sort and a
// binary search per lookup.
struct WindowKeys {
  static constexpr std::uint32_t kNone = 0xffffffffu;
  std::vector<VertexView> keys;
  // Aligned with Candidates::vertex_views; kNone off the boundary and for a view listed twice for
  // one vertex (CoarseVisibility never does; another implementation's candidates might).
  std::vector<std::uint32_t> of_candidate;
};

WindowKeys window_keys(const Candidates& candidates, const std::vector<std::uint8_t>& on_boundary,
                       const TexturePatches& patches, std::size_t num_views) {
  const auto num_vertices = static_cast<std::uint32_t>(candidates.num_vertices());
  std::vector<std::size_t> view_begin(num_views + 1, 0);
  for (std::uint32_t v = 0; v < num_vertices; ++v)
    if (on_boundary[v])
      for (const std::uint32_t view : candidates.of_vertex(v)) ++view_begin[view + 1];
  for (std::size_t i = 0; i < num_views; ++i) view_begin[i + 1] += view_begin[i];
  std::vector<VertexView> of_candidates(view_begin.back());
  {
    std::vector<std::size_t> cursor(view_begin.begin(), view_begin.end() - 1);
    for (std::uint32_t v = 0; v < num_vertices; ++v)
      if (on_boundary[v])
        for (const std::uint32_t view : candidates.of_vertex(v)) of_candidates[cursor[view]++] = {view, v};
  }
  std::vector<VertexView> own;
  for (const auto& patch : patches.patches)
    for (std::size_t i = 0; i < patch.vertices.size(); ++i)
      if (patch.boundary[i]) own.push_back({static_cast<std::uint32_t>(patch.view), patch.vertices[i]});
  std::sort(own.begin(), own.end());

  WindowKeys out;
  out.keys.resize(of_candidates.size() + own.size());
  std::merge(of_candidates.begin(), of_candidates.end(), own.begin(), own.end(), out.keys.begin());
  out.keys.erase(std::unique(out.keys.begin(), out.keys.end()), out.keys.end());

  // A vertex's keys come in ascending view order, as its candidate list does: one cursor per vertex.
  out.of_candidate.assign(candidates.vertex_views.size(), WindowKeys::kNone);
  std::vector<std::uint32_t> cursor(candidates.vertex_offsets.begin(), candidates.vertex_offsets.end() - 1);
  for (std::size_t k = 0; k < out.keys.size(); ++k) {
    const auto [view, v] = out.keys[k];
    std::uint32_t& c = cursor[v];
    while (c < candidates.vertex_offsets[v + 1] && candidates.vertex_views[c] < view) ++c;
    if (c < candidates.vertex_offsets[v + 1] && candidates.vertex_views[c] == view)
      out.of_candidate[c] = static_cast<std::uint32_t>(k);
  }
  return out;
}

// Window requests are 80 bytes each and a tile with every vertex pinned has one per (vertex,
// candidate view): built all at once they were the largest per-tile table of the run. A batch
// holds whole views only, so every photo band is still read with the same bounds as in one call
// and each sample is the same; batches go in descending view order like the photos inside one
// call (window_sampler.cpp says why).
std::vector<WindowSample> sample_in_view_batches(const scene::Scene& scene, const scene::ImageStore& images,
                                                 const scene::TriangleMesh& mesh, const std::vector<VertexView>& keys,
                                                 const std::vector<SurfaceSquare>& squares, int window,
                                                 std::size_t requests_per_batch) {
  std::vector<WindowSample> samples(keys.size());
  std::vector<WindowRequest> requests;
  std::size_t end = keys.size();
  while (end > 0) {
    std::size_t begin = end;
    while (begin > 0 && (end - begin < requests_per_batch || keys[begin - 1].view == keys[begin].view)) --begin;
    requests.resize(end - begin);
    for (std::size_t i = begin; i < end; ++i) {
      requests[i - begin] = {keys[i].view, mesh.vertices[keys[i].vertex].cast<double>()};
      if (!squares.empty()) requests[i - begin].square = squares[keys[i].vertex];
    }
    const std::vector<WindowSample> batch = sample_windows(scene, images, requests, window);
    std::copy(batch.begin(), batch.end(), samples.begin() + static_cast<std::ptrdiff_t>(begin));
    end = begin;
  }
  return samples;
}

Eigen::Vector3f mean(const std::vector<Eigen::Vector3f>& colours) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& c : colours) sum += c.cast<double>();
  return (sum / static_cast<double>(colours.size())).cast<float>();
}

// Per channel; the mean of the two middle values for an even count.
Eigen::Vector3f channel_median(const std::vector<Eigen::Vector3f>& colours) {
  Eigen::Vector3f out;
  std::vector<float> values(colours.size());
  for (int c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < colours.size(); ++i) values[i] = colours[i](c);
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    out(c) = n % 2 == 1 ? values[n / 2] : 0.5f * (values[n / 2 - 1] + values[n / 2]);
  }
  return out;
}

Eigen::Vector3f log_gain(const Eigen::Vector3f& target, const Eigen::Vector3f& own, float dark_floor) {
  const float limit = std::log(4.0f);
  const Eigen::Array3f ratio = (target.array() + dark_floor) / (own.array().max(0.0f) + dark_floor);
  return ratio.max(0.0f).log().min(limit).max(-limit).matrix();
}

}  // namespace

GlobalReferenceStats adjust_boundaries_to_global_reference(const scene::Scene& scene,
                                                           const scene::ImageStore& images,
                                                           const scene::TriangleMesh& mesh,
                                                           const Candidates& candidates,
                                                           const GlobalReferenceOptions& options,
                                                           TexturePatches& patches) {
  const int window = options.window;
  const TargetStatistic statistic = options.target;
  const WindowFootprint footprint = options.footprint;
  const AdjustmentModel model = options.model;
  const auto dark_floor = static_cast<float>(options.gain_dark_floor);
  check_candidates(candidates, mesh, scene.views.size());
  GlobalReferenceStats stats;
  patches.model = model;

  std::vector<std::uint8_t> on_boundary(mesh.num_vertices(), 0);
  for (const auto& patch : patches.patches)
    for (std::size_t i = 0; i < patch.vertices.size(); ++i)
      if (patch.boundary[i]) on_boundary[patch.vertices[i]] = 1;

  const WindowKeys windows = window_keys(candidates, on_boundary, patches, scene.views.size());
  const std::vector<VertexView>& keys = windows.keys;
  for (std::uint32_t v = 0; v < mesh.num_vertices(); ++v) stats.boundary_vertices += on_boundary[v];

  std::vector<SurfaceSquare> squares;
  if (footprint == WindowFootprint::Surface) {
    squares.resize(mesh.num_vertices());
    const std::vector<Eigen::Vector3d> normals = mesh.vertex_normal_sums();  // from the tile's faces at each vertex
    tbb::parallel_for(std::size_t{0}, mesh.num_vertices(), [&](std::size_t v) {
      if (on_boundary[v])
        squares[v] = surface_square(scene, mesh.vertices[v].cast<double>(), normals[v], candidates.of_vertex(v), window);
    });
  }
  const std::vector<WindowSample> samples = sample_in_view_batches(scene, images, mesh, keys, squares, window,
                                                                     std::max<std::size_t>(1, options.requests_per_batch));
  stats.samples = samples.size();
  auto sample_of = [&](std::uint32_t view, std::uint32_t vertex) -> const WindowSample& {
    auto it = std::lower_bound(keys.begin(), keys.end(), VertexView{view, vertex});
    return samples[static_cast<std::size_t>(it - keys.begin())];
  };

  // Target per boundary vertex, from the windows of its candidate views taken in ascending view
  // order, so it is the same in every tile that holds this position with this candidate set.
  std::vector<Eigen::Vector3f> target(mesh.num_vertices(), Eigen::Vector3f::Zero());
  std::vector<std::uint8_t> has_target(mesh.num_vertices(), 0);
  const auto find_target = [&](std::uint32_t v, std::vector<Eigen::Vector3f>& colours) {
    colours.clear();
    for (std::uint32_t c = candidates.vertex_offsets[v]; c < candidates.vertex_offsets[v + 1]; ++c) {
      const std::uint32_t k = windows.of_candidate[c];
      const WindowSample& s = k != WindowKeys::kNone ? samples[k] : sample_of(candidates.vertex_views[c], v);
      if (s.valid) colours.push_back(s.mean);
    }
    if (colours.empty()) return;
    target[v] = statistic == TargetStatistic::Median ? channel_median(colours) : mean(colours);
    has_target[v] = 1;
  };
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, static_cast<std::uint32_t>(mesh.num_vertices())),
                    [&](const tbb::blocked_range<std::uint32_t>& range) {
                      std::vector<Eigen::Vector3f> colours;  // one per task, reused across its vertices
                      for (std::uint32_t v = range.begin(); v != range.end(); ++v)
                        if (on_boundary[v]) find_target(v, colours);
                    });
  for (std::uint32_t v = 0; v < mesh.num_vertices(); ++v) stats.vertices_without_target += on_boundary[v] && !has_target[v];

  tbb::parallel_for(std::size_t{0}, patches.patches.size(), [&](std::size_t p) {
    TexturePatch& patch = patches.patches[p];
    for (std::size_t i = 0; i < patch.vertices.size(); ++i) {
      if (!patch.boundary[i]) continue;
      const std::uint32_t v = patch.vertices[i];
      const WindowSample& own = sample_of(static_cast<std::uint32_t>(patch.view), v);
      if (has_target[v] && own.valid) {
        patch.adjustment[i] = model == AdjustmentModel::Offset ? Eigen::Vector3f(target[v] - own.mean)
                                                               : log_gain(target[v], own.mean, dark_floor);
      } else {
        // No colour to aim at: MVCInterpolate fills it from its neighbours like an inner vertex.
        // Kept at zero instead, it pinned its patch to the raw photo colour right where the
        // neighbouring patch or tile is pulled to the target, a local step.
        patch.adjustment[i] = Eigen::Vector3f::Zero();
        patch.boundary[i] = 0;
      }
    }
  });
  return stats;
}

}  // namespace utx::nodes
