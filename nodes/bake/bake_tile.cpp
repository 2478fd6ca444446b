#include "nodes/bake/bake_tile.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

#include "nodes/common/atlas_packer.h"
#include "nodes/bake/cell_delivery.h"
#include "nodes/bake/chart.h"
#include "nodes/bake/chart_footprint.h"
#include "nodes/bake/chart_sampler.h"
#include "nodes/bake/faces_sidecar.h"
#include "nodes/bake/fill_chart.h"
#include "nodes/bake/glb_writer.h"
#include "nodes/bake/obj_writer.h"
#include "nodes/bake/padding_edges.h"
#include "nodes/common/page_background.h"
#include "nodes/common/triangle_raster.h"
#include "nodes/bake/surface_colour.h"
#include "nodes/bake/tile_layout.h"
#include "nodes/bake/tile_staging.h"
#include "nodes/bake/unseen_fill.h"
#include "scene/image_write.h"

namespace utx::nodes::bake {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

[[noreturn]] void bad_input(const TileInput& tile, const std::string& what) {
  throw std::invalid_argument("Bake: tile " + tile.id + ": " + what);
}

// Every inconsistency between the mesh, the labeling and the patches, reported with the item.
void check_inputs(const SceneContext& scene, const TileInput& tile, const Labeling& labeling,
                  const TexturePatches& patches) {
  if (!scene.scene || !scene.images) bad_input(tile, "the scene context has no scene or no image store");
  if (!tile.mesh) bad_input(tile, "the tile has no mesh");
  if (tile.id.empty() || tile.id.find_first_of("/\\") != std::string::npos || tile.id == "." || tile.id == "..")
    bad_input(tile, "the tile id cannot name files");
  const std::size_t num_faces = tile.mesh->num_faces(), num_vertices = tile.mesh->num_vertices();
  const std::size_t num_views = scene.scene->views.size();
  if (labeling.face_view.size() != num_faces)
    bad_input(tile, "the labeling has " + std::to_string(labeling.face_view.size()) + " faces, the mesh " +
                        std::to_string(num_faces));
  if (patches.face_patch.size() != num_faces)
    bad_input(tile, "the texture patches list " + std::to_string(patches.face_patch.size()) + " faces, the mesh " +
                        std::to_string(num_faces));
  std::vector<std::uint8_t> seen(num_faces, 0);
  for (std::size_t p = 0; p < patches.patches.size(); ++p) {
    const TexturePatch& patch = patches.patches[p];
    const std::string where = "texture patch " + std::to_string(p) + ": ";
    if (patch.view < 0 || static_cast<std::size_t>(patch.view) >= num_views)
      bad_input(tile, where + "view " + std::to_string(patch.view) + " is not one of the scene's " +
                          std::to_string(num_views) + " views");
    for (std::size_t k = 0; k < patch.vertices.size(); ++k) {
      if (patch.vertices[k] >= num_vertices)
        bad_input(tile, where + "vertex " + std::to_string(patch.vertices[k]) + " is beyond the mesh's " +
                            std::to_string(num_vertices) + " vertices");
      if (k > 0 && patch.vertices[k] <= patch.vertices[k - 1])
        bad_input(tile, where + "the vertex list is not strictly ascending at position " + std::to_string(k));
    }
    if (patch.adjustment.size() > patch.vertices.size())
      bad_input(tile, where + "has " + std::to_string(patch.adjustment.size()) + " adjustments for " +
                          std::to_string(patch.vertices.size()) + " vertices");
    if (patches.adjustments_complete && patch.adjustment.size() != patch.vertices.size())
      bad_input(tile, where + "adjustments are marked complete but " + std::to_string(patch.adjustment.size()) +
                          " of " + std::to_string(patch.vertices.size()) + " vertices have one");
    for (auto f : patch.faces) {
      if (f >= num_faces)
        bad_input(tile, where + "face " + std::to_string(f) + " is beyond the mesh's " + std::to_string(num_faces) +
                            " faces");
      if (seen[f]) bad_input(tile, where + "face " + std::to_string(f) + " is listed twice");
      seen[f] = 1;
      if (patches.face_patch[f] != p)
        bad_input(tile, where + "face " + std::to_string(f) + " belongs to patch " +
                            std::to_string(patches.face_patch[f]) + " according to face_patch");
      if (labeling.face_view[f] != patch.view)
        bad_input(tile, where + "face " + std::to_string(f) + " is labelled with view " +
                            std::to_string(labeling.face_view[f]) + " but the patch's view is " +
                            std::to_string(patch.view));
    }
  }
  for (std::size_t f = 0; f < num_faces; ++f) {
    if (seen[f]) continue;
    if (patches.face_patch[f] != UINT32_MAX)
      bad_input(tile, "face " + std::to_string(f) + " names patch " + std::to_string(patches.face_patch[f]) +
                          ", which does not list it");
    if (labeling.face_view[f] != kNoView)
      bad_input(tile, "face " + std::to_string(f) + " is labelled with view " + std::to_string(labeling.face_view[f]) +
                          " but is in no texture patch");
  }
}

// Per tile face: the mean adjustment of its three vertices in its patch (zero if untextured), for
// the sidecar and the report's adjustment map.
std::vector<Eigen::Vector3f> face_adjustments(const scene::TriangleMesh& mesh, const TexturePatches& patches) {
  std::vector<Eigen::Vector3f> out(mesh.num_faces(), Eigen::Vector3f::Zero());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const std::uint32_t p = patches.face_patch[f];
    if (p == UINT32_MAX) continue;
    for (const std::uint32_t v : mesh.faces[f])
      out[f] += patch_adjustment(patches.patches[p], v, patches.adjustments_complete) / 3.0f;
  }
  return out;
}

// Per chart vertex: the patch's adjustment.
std::vector<Eigen::Vector3f> chart_adjustments(const Chart& chart, const TexturePatch& patch, bool complete) {
  std::vector<Eigen::Vector3f> out(chart.vertices.size());
  for (std::size_t k = 0; k < chart.vertices.size(); ++k) out[k] = patch_adjustment(patch, chart.vertices[k], complete);
  return out;
}

// Faces no photo chart holds get a colour from the textured faces around them and a chart each,
// appended after the photo charts; returns the per-vertex colours those charts are baked from.
template <class Warn>
std::vector<Eigen::Vector3f> add_fill_charts(const SceneContext& scene, const TileInput& tile,
                                             const TexturePatches& patches, const BakeOptions& options,
                                             TileLayout& layout, BakedTile& result, const Warn& warn) {
  const scene::TriangleMesh& mesh = *tile.mesh;
  std::vector<std::uint32_t> face_chart(mesh.num_faces(), kNoChart);
  for (std::uint32_t c = 0; c < layout.charts.size(); ++c)
    for (const std::uint32_t f : layout.charts[c].faces) face_chart[f] = c;
  std::vector<std::uint8_t> unseen(mesh.num_faces(), 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) unseen[f] = face_chart[f] == kNoChart;
  if (std::find(unseen.begin(), unseen.end(), 1) == unseen.end()) return {};
  const std::vector<std::uint32_t> boundary = unseen_region_boundary(mesh, unseen);
  const std::vector<Eigen::Vector3f> boundary_colour =
      textured_vertex_colours(mesh, layout.charts, face_chart, patches, scene.scene->views, *scene.images, boundary);
  UnseenFill fill = fill_unseen_faces(mesh, unseen, boundary, boundary_colour);
  for (const std::uint32_t f : fill.filled_faces) layout.charts.push_back(make_fill_chart(mesh, f, options.padding));
  result.filled_faces = fill.filled_faces.size();
  if (!fill.isolated_faces.empty())
    warn("Bake: tile " + tile.id + ": " + std::to_string(fill.isolated_faces.size()) +
         " faces without a photo touch no textured face of the tile and are left untextured");
  return std::move(fill.vertex_colour);
}

double median_texel_ground_size(const scene::TriangleMesh& mesh, const std::vector<Chart>& charts) {
  std::vector<std::pair<double, double>> size_and_area;  // per chart: texel side (m), surface area (m^2)
  double total = 0;
  for (const Chart& chart : charts) {
    double surface = 0, texels = 0;
    for (std::size_t k = 0; k < chart.faces.size(); ++k) {
      const auto& c = chart.corners[k];
      surface += mesh.face_area(chart.faces[k]);
      texels += std::fabs(orient(chart.texel_uv[c[0]], chart.texel_uv[c[1]], chart.texel_uv[c[2]])) / 2;
    }
    if (!(surface > 0) || !(texels > 0)) continue;
    size_and_area.emplace_back(std::sqrt(surface / texels), surface);
    total += surface;
  }
  if (size_and_area.empty()) return 0;
  std::sort(size_and_area.begin(), size_and_area.end());
  double below = 0;
  for (const auto& [size, area] : size_and_area)
    if ((below += area) >= total / 2) return size;
  return size_and_area.back().first;
}

bool is_bake_output(const std::string& name, const std::string& id) {
  if (name == id + ".obj" || name == id + ".mtl" || name == id + ".glb") return true;
  const std::string page_prefix = id + "_page";
  return name.size() > page_prefix.size() + 4 && name.compare(0, page_prefix.size(), page_prefix) == 0 &&
         (name.compare(name.size() - 4, 4, ".png") == 0 || name.compare(name.size() - 4, 4, ".jpg") == 0);
}

}  // namespace

const graph::ParamTable<BakeOptions>& bake_option_params() {
  static const auto table =
      graph::ParamTable<BakeOptions>()
          .real("texel_density", &BakeOptions::texel_density, 0.01, 64.0,
                "chart texels per photo pixel (1 = the photo's own resolution)")
          .integer("padding", &BakeOptions::padding, 0, 64,
                   "texels of padding around every chart so filtering never bleeds: the photo under them where the "
                   "surface goes on, the chart's edge colour beyond an open edge of the surface")
          .integer("max_page_size", &BakeOptions::max_page_size, 64, 16384, "largest atlas page side, texels")
          .boolean("write_glb", &BakeOptions::write_glb, "also write a binary glTF 2.0 file with the pages embedded")
          .boolean("fill_unseen", &BakeOptions::fill_unseen,
                   "colour the faces no photo textures from the textured faces around them (false: grey)")
          .choice("page_format", &BakeOptions::page_format, {{"png", PageFormat::Png}, {"jpeg", PageFormat::Jpeg}},
                  "how atlas pages are stored: png (lossless) or jpeg (lossy, several times smaller; .jpg files, "
                  "image/jpeg in the .glb)")
          .integer("jpeg_quality", &BakeOptions::jpeg_quality, 1, 100, "JPEG quality of the pages when page_format is jpeg")
          .choice("overlap", &BakeOptions::keep_overlap, {{"drop", false}, {"keep", true}},
                  "drop: the files hold only the tile's cell (tiles.json), so every face of the scene is delivered by "
                  "one tile; keep: the whole tile mesh, its overlap with the neighbours included");
  return table;
}

void BakeOptions::check() const {
  if (const std::string problem = bake_option_params().check(*this); !problem.empty())
    throw std::invalid_argument("Bake: " + problem);
  if (max_page_size < 16 + 2 * padding)
    throw std::invalid_argument("Bake: max_page_size " + std::to_string(max_page_size) + " is too small for padding " +
                                std::to_string(padding));
}

BakedTile bake_tile(const SceneContext& scene, const TileInput& tile, const Labeling& labeling,
                    const TexturePatches& patches, const BakeOptions& options, const graph::Interrupter& interrupter,
                    const BakeWarnFn& warn_fn) {
  const auto start = Clock::now();
  options.check();
  check_inputs(scene, tile, labeling, patches);
  const auto warn = [&](const std::string& m) {
    if (warn_fn) warn_fn(m);
  };
  if (!patches.adjustments_complete)
    warn("Bake: tile " + tile.id + ": colour adjustments are incomplete; inner vertices get no adjustment");

  const scene::TriangleMesh& mesh = *tile.mesh;
  const auto& views = scene.scene->views;
  BakedTile result;
  result.faces = mesh.num_faces();

  // Charts, one patch per task; gathered in patch order so the result does not depend on threads.
  ChartOptions chart_options{options.texel_density, options.padding, options.max_page_size};
  std::vector<PatchCharts> per_patch(patches.patches.size());
  tbb::parallel_for(std::size_t{0}, patches.patches.size(), [&](std::size_t p) {
    const TexturePatch& patch = patches.patches[p];
    per_patch[p] = make_patch_charts(mesh, views[static_cast<std::size_t>(patch.view)], patch,
                                     static_cast<std::uint32_t>(p), chart_options);
  });
  TileLayout layout;
  layout.tile_id = tile.id;
  layout.mesh = &mesh;
  layout.origin = scene.scene->origin;
  layout.page_format = options.page_format;
  std::size_t unprojectable = 0;
  for (auto& pc : per_patch) {
    unprojectable += pc.unprojectable_faces.size();
    result.split_faces += pc.split_faces;
    for (auto& chart : pc.charts) {
      result.scaled_charts += chart.scaled_to_fit ? 1 : 0;
      layout.charts.push_back(std::move(chart));
    }
  }
  per_patch.clear();
  if (unprojectable > 0)
    warn("Bake: tile " + tile.id + ": " + std::to_string(unprojectable) + " faces lie behind their photo's camera" +
         (options.fill_unseen ? " and are filled like unseen faces" : " and are left untextured"));
  result.texel_ground_m = median_texel_ground_size(mesh, layout.charts);
  std::vector<Eigen::Vector3f> fill_colour;
  if (options.fill_unseen) fill_colour = add_fill_charts(scene, tile, patches, options, layout, result, warn);
  result.chart_seconds = seconds_since(start);
  interrupter.progress(0.15, "charts");
  interrupter.check_cancelled();

  const auto pack_start = Clock::now();
  // Charts are packed by the texels they write (faces and padding), not by their rectangles.
  std::vector<ColumnProfile> shapes(layout.charts.size());
  tbb::parallel_for(std::size_t{0}, layout.charts.size(), [&](std::size_t c) {
    const Chart& chart = layout.charts[c];
    shapes[c] = chart.view < 0 ? ColumnProfile::rectangle(chart.width, chart.height)
                               : photo_chart_profile(chart, options.padding);
  });
  const PackedAtlas atlas = pack_profiles(shapes, options.max_page_size);
  shapes.clear();
  for (std::size_t c = 0; c < layout.charts.size(); ++c) {
    layout.charts[c].page = atlas.placements[c].page;
    layout.charts[c].x = atlas.placements[c].x;
    layout.charts[c].y = atlas.placements[c].y;
  }
  layout.pages = atlas.pages;
  index_faces(layout);
  result.pack_seconds = seconds_since(pack_start);
  result.charts = layout.charts.size();
  result.pages = layout.pages.size();
  result.page_texels = atlas.page_texels;
  result.atlas_fill = atlas.fill();
  for (const Chart& chart : layout.charts)
    if (chart.view >= 0) result.textured_faces += chart.faces.size();
  result.untextured_faces = result.faces - result.textured_faces - result.filled_faces;
  interrupter.progress(0.2, "packed");

  TileStaging staging(tile.output_dir);
  std::vector<std::vector<std::uint32_t>> page_charts(layout.pages.size());
  for (std::uint32_t c = 0; c < layout.charts.size(); ++c)
    page_charts[static_cast<std::size_t>(layout.charts[c].page)].push_back(c);
  std::vector<std::size_t> covered(layout.charts.size(), 0);
  std::vector<std::string> files;
  // PNG pages: zlib's fastest level with one row filter encode much faster than libpng's adaptive
  // filtering at level 3, for files only a little larger (docs/results.md, Bake).
  scene::Srgb8Compression page_compression;
  page_compression.jpeg_quality = options.jpeg_quality;
  page_compression.png_level = 1;
  page_compression.png_up_filter_only = true;
  const std::vector<std::uint8_t> photo_edges = photo_padding_edges(mesh, tile.tile ? tile.tile->box : mesh.bounds());
  for (std::size_t p = 0; p < layout.pages.size(); ++p) {
    interrupter.check_cancelled();
    const auto sample_start = Clock::now();
    PageImage page;
    page.width = layout.pages[p].width;
    page.height = layout.pages[p].height;
    page.srgb8.assign(static_cast<std::size_t>(page.width) * page.height * 3, 0);
    const bool fill_background = options.page_format == PageFormat::Jpeg;
    if (fill_background) page.written.assign(static_cast<std::size_t>(page.width) * page.height, 0);
    tbb::parallel_for(std::size_t{0}, page_charts[p].size(), [&](std::size_t k) {
      const std::uint32_t c = page_charts[p][k];
      const Chart& chart = layout.charts[c];
      if (chart.view < 0) {
        covered[c] = bake_fill_chart(chart, fill_colour, page);
        return;
      }
      const scene::View& view = views[static_cast<std::size_t>(chart.view)];
      const scene::ImageRegion photo = scene.images->read_rgb(
          view.image_path, chart_photo_rect(chart, view.camera.width(), view.camera.height()));
      covered[c] = bake_chart(chart, photo, chart_adjustments(chart, patches.patches[chart.patch], patches.adjustments_complete),
                              patches.model, options.padding, photo_edges, page);
    });
    if (fill_background) fill_unwritten_texels(page);
    result.sample_seconds += seconds_since(sample_start);
    const auto write_start = Clock::now();
    files.push_back(layout.page_file(static_cast<int>(p)));
    scene::write_srgb8_image(staging.dir() / files.back(), page.width, page.height, 3, page.srgb8, page_compression);
    result.write_seconds += seconds_since(write_start);
    interrupter.progress(0.2 + 0.7 * static_cast<double>(p + 1) / layout.pages.size(), "page " + std::to_string(p));
  }
  std::size_t covered_texels = 0;
  for (auto n : covered) covered_texels += n;
  result.covered_fill = atlas.page_texels ? static_cast<double>(covered_texels) / atlas.page_texels : 0.0;

  const auto write_start = Clock::now();
  // Only the cell goes into the files; the texels were sampled for the whole mesh, so the pieces
  // keep exactly the texture they had.
  scene::TriangleMesh delivered_mesh;
  TileLayout delivered_layout;
  const TileLayout* delivered = &layout;
  if (!options.keep_overlap && tile.tile && !tile.tile->cell.unbounded()) {
    CellDeliveryCounts counts;
    delivered_layout = deliver_cell(layout, tile.tile->cell, tile.tile->overlap, delivered_mesh, counts);
    delivered = &delivered_layout;
    result.delivered_faces = counts.delivered_faces;
    result.dropped_faces = counts.dropped_faces;
    result.cut_faces = counts.cut_faces;
  } else {
    result.delivered_faces = mesh.num_faces();
  }
  // glTF has no empty mesh (a mesh holds at least one primitive), so a tile that delivers nothing
  // has no GLB; the tileset leaves it out as it does a tile without one.
  const bool empty_delivery = result.delivered_faces == 0;
  if (empty_delivery)
    warn("Bake: tile " + tile.id + ": no face lies in the tile's cell; its OBJ is empty and it has no GLB");
  write_obj(*delivered, staging.dir());
  files.push_back(tile.id + ".obj");
  files.push_back(tile.id + ".mtl");
  if (options.write_glb && !empty_delivery) {
    files.push_back(tile.id + ".glb");
    write_glb(*delivered, staging.dir(), staging.dir() / files.back());
  }
  files.push_back(tile.id + ".faces.json");
  write_faces_sidecar(*delivered, views, result, {patches.model, face_adjustments(mesh, patches)}, staging.dir() / files.back());
  staging.commit(files, &is_bake_output, tile.id);
  result.write_seconds += seconds_since(write_start);

  const std::filesystem::path dir = tile.output_dir;
  result.obj_path = dir / (tile.id + ".obj");
  result.mtl_path = dir / (tile.id + ".mtl");
  if (options.write_glb && !empty_delivery) result.glb_path = dir / (tile.id + ".glb");
  result.faces_json_path = dir / (tile.id + ".faces.json");
  for (std::size_t p = 0; p < layout.pages.size(); ++p) result.page_paths.push_back(dir / layout.page_file(static_cast<int>(p)));
  result.total_seconds = seconds_since(start);
  interrupter.progress(1.0, "written");
  return result;
}

}  // namespace utx::nodes::bake
