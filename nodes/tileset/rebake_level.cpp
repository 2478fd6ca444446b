#include "nodes/tileset/rebake_level.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include "nodes/common/atlas_packer.h"
#include "nodes/common/page_background.h"
#include "nodes/common/triangle_raster.h"
#include "nodes/tileset/axis_charts.h"
#include "nodes/tileset/finer_surface.h"
#include "nodes/tileset/page_resample.h"
#include "nodes/tileset/tile_surface.h"
#include "scene/image_write.h"

namespace utx::nodes::tileset {
namespace {

// A coarser texel spans this many of the finer level's, each way: the pages' halving.
constexpr double kTexelGrowth = 2.0;
// A texel that no finer face covers looks first among the finer faces this many texels around its face.
constexpr float kNearTexels = 2.0f;

// Bakes one chart into its footprint on `page` (only texels its faces cover and their
// dilation by `padding`, which no other chart's profile reaches). The finer faces near the chart
// are projected along its axis like the chart itself: a texel takes the colour of the finer face
// over it whose depth is nearest the coarser surface's there, within `far` (the simplifier's
// error). A texel that no such face covers (the coarser surface reaches past the finer one's
// outline) takes the colour at the nearest point of the finer faces within `near` of its face,
// or failing that within `far`.
void bake_chart(const AxisChart& chart, const Placement& at, const TileSurface& surface,
                const std::vector<std::uint32_t>& indices, const FinerSurface& finer, float near, float far, int padding,
                PageImage& page) {
  const int w = chart.width, h = chart.height;
  const std::size_t texels = static_cast<std::size_t>(w) * h;
  std::vector<Eigen::Vector3f> colour(texels, Eigen::Vector3f::Zero());
  std::vector<std::uint8_t> done(texels, 0);
  const std::vector<std::int32_t>& face_at = chart.texel_face;
  const auto corner_positions = [&](std::size_t k) {
    const std::size_t f = chart.faces[k];
    return std::array<Eigen::Vector3f, 3>{surface.positions[indices[3 * f]], surface.positions[indices[3 * f + 1]],
                                          surface.positions[indices[3 * f + 2]]};
  };
  // The point of chart face k under texel t's centre (weights clamped: the centroid texel of a
  // face too small for a centre lies outside it).
  const auto point_of = [&](std::size_t k, std::size_t t) -> Eigen::Vector3f {
    const auto& corner = chart.corners[k];
    const Eigen::Vector2d centre(static_cast<double>(t % static_cast<std::size_t>(w)) + 0.5,
                                 static_cast<double>(t / static_cast<std::size_t>(w)) + 0.5);
    const Eigen::Vector2d &a = chart.texel_uv[corner[0]], &b = chart.texel_uv[corner[1]], &c = chart.texel_uv[corner[2]];
    const double area = orient(a, b, c);
    Eigen::Vector3d weight = Eigen::Vector3d::Constant(1.0 / 3);
    if (area != 0) {
      weight = Eigen::Vector3d(orient(b, c, centre), orient(c, a, centre), orient(a, b, centre)) / area;
      weight = weight.cwiseMax(0.0);
      weight /= weight.sum() > 0 ? weight.sum() : 1.0;
    }
    const auto p = corner_positions(k);
    return static_cast<float>(weight[0]) * p[0] + static_cast<float>(weight[1]) * p[1] + static_cast<float>(weight[2]) * p[2];
  };
  std::vector<float> depth(texels, 0.0f);
  for (std::size_t t = 0; t < texels; ++t)
    if (face_at[t] >= 0) depth[t] = static_cast<float>(chart.depth_of(point_of(static_cast<std::size_t>(face_at[t]), t)));
  Eigen::AlignedBox3f chart_box;
  for (std::size_t k = 0; k < chart.faces.size(); ++k)
    for (const auto& v : corner_positions(k)) chart_box.extend(v);
  std::vector<std::uint32_t> nearby;
  finer.faces_near(chart_box, far, nearby);

  // Projection: the finer face nearest in depth wins each texel.
  std::vector<float> best(texels, far);
  const Eigen::Vector3f direction = chart.direction();
  for (const std::uint32_t g : nearby) {
    if (!(finer.normal(g).dot(direction) > 0)) continue;  // seen edge-on or from behind along the axis
    const auto& q = finer.corners(g);
    const std::array<double, 3> d{chart.depth_of(q[0]), chart.depth_of(q[1]), chart.depth_of(q[2])};
    rasterize_triangle(chart.texel_of(q[0]), chart.texel_of(q[1]), chart.texel_of(q[2]), w, h,
                       [&](int i, int j, double wa, double wb, double wc) {
                         const std::size_t t = static_cast<std::size_t>(j) * w + i;
                         if (face_at[t] < 0) return;
                         const auto gap = static_cast<float>(std::abs(wa * d[0] + wb * d[1] + wc * d[2] - depth[t]));
                         if (gap >= best[t]) return;
                         best[t] = gap;
                         colour[t] = finer.colour_on(g, static_cast<float>(wa), static_cast<float>(wb), static_cast<float>(wc));
                         done[t] = 1;
                       });
  }

  // The rest: the nearest point, searched per chart face.
  std::vector<std::uint32_t> close, wide;
  std::int32_t searched_face = -1;
  std::size_t close_hint = 0, wide_hint = 0;
  bool wide_ready = false;
  for (std::size_t t = 0; t < texels; ++t) {
    if (face_at[t] < 0 || done[t]) continue;
    done[t] = 1;
    const std::int32_t k = face_at[t];
    const std::size_t f = chart.faces[static_cast<std::size_t>(k)];
    const std::array<Eigen::Vector3f, 3> p = corner_positions(static_cast<std::size_t>(k));
    Eigen::AlignedBox3f box;
    for (const auto& v : p) box.extend(v);
    if (k != searched_face) {
      searched_face = k;
      finer.faces_near(box, near, close);
      wide_ready = false;
      close_hint = wide_hint = 0;
    }
    Eigen::Vector3f normal = (p[1] - p[0]).cross(p[2] - p[0]);
    if (!(normal.norm() > 0))
      normal = surface.normals[indices[3 * f]] + surface.normals[indices[3 * f + 1]] + surface.normals[indices[3 * f + 2]];
    normal.normalize();
    const Eigen::Vector3f point = point_of(static_cast<std::size_t>(k), t);
    FinerSurface::Colour c;
    bool have = false;
    if (!close.empty()) {
      c = finer.colour_near(point, normal, close, close_hint);
      have = true;
    }
    if (!have || c.distance > near) {
      if (!wide_ready) {
        finer.faces_near(box, far, wide);
        wide_ready = true;
      }
      if (!wide.empty()) {
        c = finer.colour_near(point, normal, wide, wide_hint);
        have = true;
      }
    }
    colour[t] = have ? c.linear : Eigen::Vector3f::Constant(static_cast<float>(kUntexturedLinear));
  }
  // Padding: each round gives the unwritten texels next to written ones the mean of those.
  for (int round = 0; round < padding; ++round) {
    std::vector<std::uint8_t> next = done;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const std::size_t t = static_cast<std::size_t>(j) * w + i;
        if (done[t]) continue;
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        int count = 0;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int x = i + di, y = j + dj;
            if (x < 0 || y < 0 || x >= w || y >= h) continue;
            const std::size_t s = static_cast<std::size_t>(y) * w + x;
            if (done[s]) {
              sum += colour[s];
              ++count;
            }
          }
        if (count == 0) continue;
        colour[t] = sum / static_cast<float>(count);
        next[t] = 1;
      }
    done = std::move(next);
  }
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const std::size_t t = static_cast<std::size_t>(j) * w + i;
      if (!done[t]) continue;
      const std::size_t q = static_cast<std::size_t>(at.y + j) * page.width + static_cast<std::size_t>(at.x + i);
      for (int ch = 0; ch < 3; ++ch) page.srgb8[3 * q + ch] = scene::srgb8_from_linear(colour[t][ch]);
      page.written[q] = 1;
    }
}

// The tile's simplified faces as one untextured primitive.
LodPrimitive untextured_primitive(const std::string& tile, const TileSurface& surface, const std::vector<std::uint32_t>& indices) {
  LodPrimitive q;
  q.tile = tile;
  std::vector<std::uint32_t> remap(surface.positions.size(), UINT32_MAX);
  for (const std::uint32_t i : indices) {
    if (remap[i] == UINT32_MAX) {
      remap[i] = static_cast<std::uint32_t>(q.positions.size());
      q.positions.push_back(surface.positions[i]);
      q.normals.push_back(surface.normals[i]);
      q.views.push_back(surface.views[i]);
    }
    q.indices.push_back(remap[i]);
  }
  return q;
}

struct RebakedTile {
  std::vector<LodPrimitive> primitives;  // pages numbered from 0 within the tile
  std::vector<std::vector<std::uint8_t>> pages;
  double error = 0;
};

// One tile's surface at the finer level and what the simplifier keeps of it.
struct SimplifiedTile {
  std::string tile;
  std::vector<std::size_t> primitives;
  TileSurface surface;
  SimplifiedTriangles kept;
};

SimplifiedTile simplify_tile(const LodMesh& finer, const std::string& tile, double keep) {
  SimplifiedTile s;
  s.tile = tile;
  s.primitives = primitives_of_tile(finer, tile);
  s.surface = weld_tile_surface(finer, s.primitives);
  s.kept = simplify_triangles(s.surface.positions, s.surface.indices, keep);
  return s;
}

RebakedTile rebake_tile(const LodMesh& finer, const SimplifiedTile& simplified, const RebakeOptions& options) {
  const std::string& tile = simplified.tile;
  const std::vector<std::size_t>& primitives = simplified.primitives;
  const TileSurface& surface = simplified.surface;
  const SimplifiedTriangles& kept = simplified.kept;
  RebakedTile out;
  out.error = kept.error;
  const double footprint = texel_footprint(finer, primitives);
  if (footprint <= 0) {
    out.primitives.push_back(untextured_primitive(tile, surface, kept.indices));
    return out;
  }
  AxisChartOptions chart_options;
  chart_options.texel_size = kTexelGrowth * footprint;
  chart_options.padding = options.padding;
  chart_options.max_side = options.max_page_side;
  const std::vector<AxisChart> charts = make_axis_charts(surface.positions, kept.indices, chart_options);
  std::vector<ColumnProfile> profiles;
  profiles.reserve(charts.size());
  for (const auto& chart : charts) profiles.push_back(dilated_column_profile(chart.covered(), chart.width, chart.height, options.padding));
  const PackedAtlas atlas = pack_profiles(profiles, options.max_page_side);

  const FinerSurface source(finer, primitives);
  std::vector<PageImage> pages(atlas.pages.size());
  for (std::size_t i = 0; i < pages.size(); ++i) {
    pages[i].width = atlas.pages[i].width;
    pages[i].height = atlas.pages[i].height;
    pages[i].srgb8.assign(static_cast<std::size_t>(pages[i].width) * pages[i].height * 3, 0);
    pages[i].written.assign(static_cast<std::size_t>(pages[i].width) * pages[i].height, 0);
  }
  // A coarser face lies within the simplifier's error of the finer surface.
  const auto near = static_cast<float>(kNearTexels * chart_options.texel_size);
  const float far = std::max(near, static_cast<float>(kept.error + chart_options.texel_size));
  tbb::parallel_for(std::size_t{0}, charts.size(), [&](std::size_t c) {
    const Placement& at = atlas.placements[c];
    bake_chart(charts[c], at, surface, kept.indices, source, near, far, options.padding,
               pages[static_cast<std::size_t>(at.page)]);
  });
  out.pages.resize(pages.size());
  tbb::parallel_for(std::size_t{0}, pages.size(), [&](std::size_t i) {
    if (options.jpeg_quality > 0) fill_unwritten_texels(pages[i]);
    out.pages[i] = encode_page(pages[i].srgb8, pages[i].width, pages[i].height, options.jpeg_quality, options.jpeg_chroma);
  });
  out.primitives.resize(pages.size());
  for (std::size_t i = 0; i < pages.size(); ++i) {
    out.primitives[i].tile = tile;
    out.primitives[i].page = static_cast<int>(i);
  }
  for (std::size_t c = 0; c < charts.size(); ++c) {
    const AxisChart& chart = charts[c];
    const Placement& at = atlas.placements[c];
    LodPrimitive& q = out.primitives[static_cast<std::size_t>(at.page)];
    const PageImage& page = pages[static_cast<std::size_t>(at.page)];
    const auto base = static_cast<std::uint32_t>(q.positions.size());
    for (std::size_t v = 0; v < chart.vertices.size(); ++v) {
      const std::uint32_t s = chart.vertices[v];
      q.positions.push_back(surface.positions[s]);
      q.normals.push_back(surface.normals[s]);
      q.views.push_back(surface.views[s]);
      q.texcoords.emplace_back(static_cast<float>((at.x + chart.texel_uv[v].x()) / page.width),
                               static_cast<float>((at.y + chart.texel_uv[v].y()) / page.height));
    }
    for (const auto& corner : chart.corners)
      for (const std::uint32_t k : corner) q.indices.push_back(base + k);
  }
  return out;
}

}  // namespace

std::optional<SimplifyResult> rebake_coarser_level(const LodMesh& finer, const RebakeOptions& options) {
  const std::vector<std::string> tiles = tiles_of(finer);
  std::vector<SimplifiedTile> simplified(tiles.size());
  tbb::parallel_for(std::size_t{0}, tiles.size(), [&](std::size_t i) { simplified[i] = simplify_tile(finer, tiles[i], options.keep); });
  std::size_t kept_faces = 0;
  for (const auto& s : simplified) kept_faces += s.kept.indices.size() / 3;
  if (static_cast<double>(kept_faces) > options.max_kept * static_cast<double>(finer.faces())) return std::nullopt;
  std::vector<RebakedTile> parts(tiles.size());
  tbb::parallel_for(std::size_t{0}, tiles.size(), [&](std::size_t i) { parts[i] = rebake_tile(finer, simplified[i], options); });
  SimplifyResult result;
  result.mesh.translation = finer.translation;
  for (RebakedTile& part : parts) {
    const int offset = static_cast<int>(result.mesh.pages.size());
    for (auto& page : part.pages) result.mesh.pages.push_back(std::move(page));
    for (auto& p : part.primitives) {
      if (p.indices.empty()) continue;
      if (p.page >= 0) p.page += offset;
      result.mesh.primitives.push_back(std::move(p));
    }
    result.error = std::max(result.error, part.error);
  }
  return result;
}

}  // namespace utx::nodes::tileset
