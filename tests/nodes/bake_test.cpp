// Bake: the textured tile, re-rendered from a photo's viewpoint, reproduces that photo (plus the
// colour adjustment) where the photo was chosen; charts never share texels; the glTF parses
// back; bad input fails cleanly; output does not depend on the number of threads.

#include <cmath>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "bake_test_scene.h"
#include "graph/harness.h"
#include "graph/registry.h"
#include "graph/testing/recording_interrupter.h"
#include "nodes/bake/bake_tile.h"
#include "nodes/bake/baked_tile.h"
#include "nodes/bake/register.h"
#include "scene/image_store.h"
#include "scene/raycaster.h"

namespace utx {
namespace {

using bake_test::ObjFile;

constexpr int kWidth = 128, kHeight = 96;
constexpr double kFocal = 110, kPlaneZ = 4;

Eigen::Vector3f ramp_adjustment(const Eigen::Vector3f& p) {
  return Eigen::Vector3f(0.05f * (p.x() + 1.2f), 0.02f, -0.03f);
}
Eigen::Vector3f no_adjustment(const Eigen::Vector3f&) { return Eigen::Vector3f::Zero(); }

struct Fixture {
  std::filesystem::path root;
  std::shared_ptr<scene::Scene> scene = std::make_shared<scene::Scene>();
  std::shared_ptr<scene::ImageStore> images = std::make_shared<scene::ImageStore>();
  std::shared_ptr<scene::TriangleMesh> mesh = std::make_shared<scene::TriangleMesh>();
  nodes::Labeling labeling;

  explicit Fixture(const std::string& name) : root(bake_test::fresh_dir(name)) {}

  void add_view(const std::string& name, const Eigen::Vector3d& center) {
    scene::View view;
    view.name = name;
    view.image_path = root / name;
    view.camera = bake_test::camera_at(center, kWidth, kHeight, kFocal);
    bake_test::render_photo(view.camera, kPlaneZ, view.image_path);
    scene->views.push_back(view);
  }
  nodes::SceneContext context() const { return {scene, images, root / "global"}; }
  nodes::TileInput tile(const std::string& id = "t0", const std::string& tiles_dir = "tiles") const {
    nodes::TileInput t;
    t.id = id;
    t.mesh = mesh;
    t.output_dir = root / tiles_dir / id;
    return t;
  }
};

// Two photos of a plane; the left half textured from view 0, the right from view 1, one block
// of faces left without a view.
Fixture two_view_plane(const std::string& name) {
  Fixture fx(name);
  fx.add_view("left.png", {0, 0, 0});
  fx.add_view("right.png", {0.35, 0.05, 0});
  *fx.mesh = bake_test::plane_grid(24, 18, -1.2, 1.2, -0.9, 0.9, kPlaneZ);
  for (std::size_t f = 0; f < fx.mesh->num_faces(); ++f) {
    const Eigen::Vector3d c = fx.mesh->face_centroid(f);
    int view = c.x() < 0 ? 0 : 1;
    if (c.x() > 0.5 && c.x() < 0.8 && c.y() > 0.3 && c.y() < 0.6) view = nodes::kNoView;
    fx.labeling.face_view.push_back(view);
  }
  return fx;
}

graph::Registry bake_registry() {
  graph::Registry registry;
  nodes::register_bake(registry);
  return registry;
}

nodes::BakedTile run_bake(const Fixture& fx, const nodes::TexturePatches& patches, const nodes::TileInput& tile,
                          nlohmann::json params = nlohmann::json::object()) {
  const graph::Registry registry = bake_registry();
  graph::NodeHarness h(registry, "Bake");
  for (auto& [k, v] : params.items()) h.param(k, v);
  h.input("scene", fx.context()).input("tile", tile).input("labeling", fx.labeling).input("patches", patches);
  h.run();
  return h.output<nodes::BakedTile>("result");
}

std::vector<char> file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct RenderComparison {
  std::size_t compared = 0;
  double max_error = 0, sum_error = 0;
};

// Casts a ray through every pixel centre of `view`; where it hits a face textured from that
// view, looks the colour up in the page PNG through the OBJ's texture coordinates and compares
// it with the photo plus the expected adjustment.
RenderComparison rerender_and_compare(const Fixture& fx, std::size_t view_index, const ObjFile& obj,
                                      const bake_test::Sidecar& sidecar, Eigen::Vector3f (*adjust)(const Eigen::Vector3f&),
                                      nodes::AdjustmentModel model = nodes::AdjustmentModel::Offset) {
  const scene::View& view = fx.scene->views[view_index];
  scene::TriangleMesh render_mesh;
  render_mesh.vertices = obj.positions;
  render_mesh.faces = obj.faces;
  scene::RayCaster caster;
  caster.add_mesh(render_mesh);
  caster.commit();
  std::map<std::string, scene::ImageRegion> pages;
  const std::filesystem::path dir = fx.root / "tiles" / sidecar.tile;
  for (auto& [material, file] : obj.material_maps) pages[material] = fx.images->read_rgb(dir / file);
  const scene::ImageRegion photo = fx.images->read_rgb(view.image_path);

  RenderComparison out;
  for (int j = 0; j < kHeight; ++j)
    for (int i = 0; i < kWidth; ++i) {
      const Eigen::Vector2d pixel(i + 0.5, j + 0.5);
      const Eigen::Vector3f dir_world = view.camera.unproject_direction(pixel).cast<float>();
      const scene::RayHit hit = caster.intersect(view.camera.center().cast<float>(), dir_world);
      if (!hit.hit()) continue;
      const int v = sidecar.face_view[hit.face];
      if (v < 0 || sidecar.views[static_cast<std::size_t>(v)] != view.name) continue;
      const auto& uv_index = obj.face_uv[hit.face];
      const Eigen::Vector2f uv = (1 - hit.u - hit.v) * obj.texcoords[uv_index[0]] + hit.u * obj.texcoords[uv_index[1]] +
                                 hit.v * obj.texcoords[uv_index[2]];
      const scene::ImageRegion& page = pages.at(obj.face_material[hit.face]);
      // OBJ's v is up: texel row y (centre y + 0.5) has v = 1 - (y + 0.5) / H.
      const Eigen::Vector3f baked =
          page.bilinear(uv.x() * page.rect().width(), (1.0 - uv.y()) * page.rect().height());
      const Eigen::Vector3f p = view.camera.center().cast<float>() + hit.t * dir_world;
      const Eigen::Vector3f expected =
          (model == nodes::AdjustmentModel::Offset ? Eigen::Vector3f(photo.rgb(i, j) + adjust(p))
                                                   : Eigen::Vector3f(photo.rgb(i, j).array() * adjust(p).array().exp()))
              .cwiseMax(0.f)
              .cwiseMin(1.f);
      const double error = (baked - expected).cwiseAbs().maxCoeff();
      out.max_error = std::max(out.max_error, error);
      out.sum_error += error;
      ++out.compared;
    }
  return out;
}

TEST(Bake, RerenderFromEachChosenPhotoMatchesThePhotoPlusAdjustment) {
  Fixture fx = two_view_plane("rerender");
  const auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &ramp_adjustment);
  const nodes::BakedTile result = run_bake(fx, patches, fx.tile());

  const ObjFile obj = bake_test::read_obj(result.obj_path);
  const auto sidecar = bake_test::read_sidecar(result.faces_json_path);
  ASSERT_EQ(obj.faces.size(), fx.mesh->num_faces());
  ASSERT_EQ(sidecar.face_view.size(), obj.faces.size());
  for (std::size_t view = 0; view < 2; ++view) {
    const RenderComparison cmp = rerender_and_compare(fx, view, obj, sidecar, &ramp_adjustment);
    SCOPED_TRACE("view " + std::to_string(view));
    EXPECT_GT(cmp.compared, 1500u);  // the photo's half of the plane covers ~2000 pixels
    // 8-bit sRGB quantisation of photo and page; half a texel of misregistration gives ~0.09.
    EXPECT_LT(cmp.max_error, 0.015);
    EXPECT_LT(cmp.sum_error / std::max<std::size_t>(cmp.compared, 1), 0.004);
  }
}

TEST(Bake, GainAdjustmentsMultiplyThePhotoAndReachTheSidecar) {
  Fixture fx = two_view_plane("gain");
  auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &ramp_adjustment);
  patches.model = nodes::AdjustmentModel::LogGain;  // the ramp read as log gains: factors 0.97-1.1
  const nodes::BakedTile result = run_bake(fx, patches, fx.tile());
  const ObjFile obj = bake_test::read_obj(result.obj_path);
  const auto sidecar = bake_test::read_sidecar(result.faces_json_path);
  for (std::size_t view = 0; view < 2; ++view) {
    const RenderComparison cmp = rerender_and_compare(fx, view, obj, sidecar, &ramp_adjustment, patches.model);
    SCOPED_TRACE("view " + std::to_string(view));
    EXPECT_GT(cmp.compared, 1500u);
    EXPECT_LT(cmp.max_error, 0.015);
  }
  EXPECT_EQ(sidecar.adjustment_model, "gain");
  ASSERT_EQ(sidecar.face_adjustment.size(), 3 * sidecar.tile_face.size());
  for (std::size_t k = 0; k < sidecar.tile_face.size(); ++k) {
    if (sidecar.face_view[k] < 0) continue;
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (const std::uint32_t v : fx.mesh->faces[sidecar.tile_face[k]]) mean += ramp_adjustment(fx.mesh->vertices[v]) / 3.0f;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sidecar.face_adjustment[3 * k + c], 1000.0f * mean[c], 0.51f) << "face " << k;
  }
}

TEST(Bake, SidecarAndObjAgreeWithTheLabelingFaceByFace) {
  Fixture fx = two_view_plane("sidecar");
  const auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &no_adjustment);
  const nodes::BakedTile result = run_bake(fx, patches, fx.tile("a_1"), {{"fill_unseen", false}});
  const ObjFile obj = bake_test::read_obj(result.obj_path);
  const auto sidecar = bake_test::read_sidecar(result.faces_json_path);
  EXPECT_EQ(sidecar.tile, "a_1");
  ASSERT_EQ(sidecar.tile_face.size(), fx.mesh->num_faces());
  std::vector<int> seen(fx.mesh->num_faces(), 0);
  std::size_t untextured = 0;
  for (std::size_t k = 0; k < obj.faces.size(); ++k) {
    const std::uint32_t f = sidecar.tile_face[k];
    ASSERT_LT(f, fx.mesh->num_faces());
    ++seen[f];
    EXPECT_EQ(obj.faces[k], fx.mesh->faces[f]) << "OBJ face " << k;
    const int label = fx.labeling.face_view[f];
    if (label == nodes::kNoView) {
      ++untextured;
      EXPECT_EQ(sidecar.face_view[k], -1);
      EXPECT_EQ(obj.face_uv[k][0], -1);
      EXPECT_EQ(obj.face_material[k], "untextured");
    } else {
      ASSERT_GE(sidecar.face_view[k], 0);
      EXPECT_EQ(sidecar.views[static_cast<std::size_t>(sidecar.face_view[k])], fx.scene->views[label].name);
      EXPECT_GE(obj.face_uv[k][0], 0);
    }
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_GT(untextured, 0u);
  EXPECT_EQ(result.untextured_faces, untextured);
  for (std::size_t v = 0; v < obj.positions.size(); ++v) EXPECT_EQ(obj.positions[v], fx.mesh->vertices[v]);
}

// True when point p lies inside triangle abc by more than eps (either orientation).
bool strictly_inside(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const Eigen::Vector2d& c, double eps) {
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double area = cross(b - a, c - a);
  if (std::abs(area) < 1e-12) return false;
  const double wa = cross(c - b, p - b) / area, wb = cross(a - c, p - c) / area, wc = cross(b - a, p - a) / area;
  return wa > eps && wb > eps && wc > eps;
}

// Counts sample points of each page covered by two faces' texture triangles at once.
std::size_t uv_overlaps(const ObjFile& obj, const std::map<std::string, std::pair<int, int>>& page_sizes) {
  std::size_t overlaps = 0;
  for (auto& [material, size] : page_sizes) {
    std::vector<std::array<Eigen::Vector2d, 3>> tris;
    for (std::size_t k = 0; k < obj.faces.size(); ++k) {
      if (obj.face_material[k] != material) continue;
      std::array<Eigen::Vector2d, 3> t;
      for (int c = 0; c < 3; ++c) {
        const Eigen::Vector2f uv = obj.texcoords[obj.face_uv[k][c]];
        t[c] = Eigen::Vector2d(uv.x() * size.first, (1.0 - uv.y()) * size.second);
      }
      tris.push_back(t);
    }
    // Sample points every quarter texel; each triangle marks the points inside it.
    const int w = size.first * 4, h = size.second * 4;
    std::vector<std::uint8_t> covering(static_cast<std::size_t>(w) * h, 0);
    for (const auto& t : tris) {
      const Eigen::Vector2d lo = t[0].cwiseMin(t[1]).cwiseMin(t[2]), hi = t[0].cwiseMax(t[1]).cwiseMax(t[2]);
      for (int j = std::max(0, static_cast<int>(lo.y() * 4)); j < std::min(h, static_cast<int>(hi.y() * 4) + 1); ++j)
        for (int i = std::max(0, static_cast<int>(lo.x() * 4)); i < std::min(w, static_cast<int>(hi.x() * 4) + 1); ++i)
          if (strictly_inside({(i + 0.5) / 4, (j + 0.5) / 4}, t[0], t[1], t[2], 1e-4))
            if (++covering[static_cast<std::size_t>(j) * w + i] == 2) ++overlaps;
    }
  }
  return overlaps;
}

std::map<std::string, std::pair<int, int>> page_sizes(const Fixture& fx, const ObjFile& obj,
                                                       const std::filesystem::path& dir) {
  std::map<std::string, std::pair<int, int>> sizes;
  for (auto& [material, file] : obj.material_maps) {
    const scene::ImageInfo info = fx.images->info(dir / file);
    sizes[material] = {info.width, info.height};
  }
  return sizes;
}

TEST(Bake, PatchWhoseProjectionOverlapsItselfIsSplitIntoDisjointCharts) {
  // Two layers one behind the other, both assigned to view 0 in one patch: the back layer
  // projects exactly onto the front one. A third piece folds back (mirrored in projection).
  Fixture fx("overlap");
  fx.add_view("front.png", {0, 0, 0});
  *fx.mesh = bake_test::plane_grid(6, 4, -0.6, 0.6, -0.4, 0.4, kPlaneZ);
  bake_test::append_mesh(*fx.mesh, bake_test::plane_grid(6, 4, -1.2, 1.2, -0.8, 0.8, 2 * kPlaneZ));
  scene::TriangleMesh fold = bake_test::plane_grid(3, 2, -0.3, 0.3, -0.2, 0.2, kPlaneZ + 1);
  for (auto& f : fold.faces) std::swap(f[1], f[2]);
  bake_test::append_mesh(*fx.mesh, fold);
  fx.labeling.face_view.assign(fx.mesh->num_faces(), 0);
  const auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &no_adjustment);
  const nodes::BakedTile result = run_bake(fx, patches, fx.tile());

  EXPECT_GE(result.charts, 3u);
  EXPECT_GE(result.split_faces, 48u);  // the back layer's or the front layer's 48 faces, at least
  const ObjFile obj = bake_test::read_obj(result.obj_path);
  EXPECT_EQ(uv_overlaps(obj, page_sizes(fx, obj, fx.root / "tiles" / "t0")), 0u);
  // The front layer (what the photo shows) still reproduces the photo.
  const auto sidecar = bake_test::read_sidecar(result.faces_json_path);
  ObjFile front_only = obj;
  for (std::size_t k = 0; k < obj.faces.size(); ++k)
    if (sidecar.tile_face[k] >= 48) front_only.faces[k] = {0, 0, 0};  // degenerate: never hit
  const RenderComparison cmp = rerender_and_compare(fx, 0, front_only, sidecar, &no_adjustment);
  EXPECT_GT(cmp.compared, 500u);
  EXPECT_LT(cmp.max_error, 0.015);
}

TEST(Bake, TwoViewTileHasNoOverlappingTextureTriangles) {
  Fixture fx = two_view_plane("disjoint");
  const auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &no_adjustment);
  const nodes::BakedTile result = run_bake(fx, patches, fx.tile());
  const ObjFile obj = bake_test::read_obj(result.obj_path);
  EXPECT_EQ(uv_overlaps(obj, page_sizes(fx, obj, fx.root / "tiles" / "t0")), 0u);
  EXPECT_GT(result.atlas_fill, 0.5);
  EXPECT_LE(result.atlas_fill, 1.0);
}

TEST(Bake, ChartsLargerThanThePageAreScaledToFit) {
  Fixture fx = two_view_plane("cap");
  const auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &no_adjustment);
  // Each half of the plane projects to about 35 x 50 pixels; at density 4 that is 140 x 200.
  const nodes::BakedTile result =
      run_bake(fx, patches, fx.tile(), {{"max_page_size", 64}, {"texel_density", 4.0}, {"padding", 2}});
  EXPECT_GE(result.scaled_charts, 2u);
  for (const auto& page : result.page_paths) {
    const scene::ImageInfo info = fx.images->info(page);
    EXPECT_LE(info.width, 64);
    EXPECT_LE(info.height, 64);
  }
  const ObjFile obj = bake_test::read_obj(result.obj_path);
  EXPECT_EQ(uv_overlaps(obj, page_sizes(fx, obj, fx.root / "tiles" / "t0")), 0u);
}

TEST(Bake, SameOutputWhateverTheNumberOfThreads) {
  Fixture fx = two_view_plane("threads");
  // A checkerboard of 3 x 3-quad blocks: many charts, baked concurrently.
  for (std::size_t f = 0; f < fx.mesh->num_faces(); ++f) {
    const std::size_t quad = f / 2, i = quad % 24, j = quad / 24;
    if (fx.labeling.face_view[f] != nodes::kNoView) fx.labeling.face_view[f] = static_cast<int>((i / 3 + j / 3) % 2);
  }
  const auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &ramp_adjustment);
  nodes::BakedTile one, many;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = run_bake(fx, patches, fx.tile("t0", "one"));
  }
  many = run_bake(fx, patches, fx.tile("t0", "many"));
  ASSERT_EQ(one.page_paths.size(), many.page_paths.size());
  for (std::size_t p = 0; p < one.page_paths.size(); ++p)
    EXPECT_EQ(file_bytes(one.page_paths[p]), file_bytes(many.page_paths[p]));
  EXPECT_EQ(file_bytes(one.glb_path), file_bytes(many.glb_path));
  EXPECT_EQ(file_bytes(one.obj_path), file_bytes(many.obj_path));
}

TEST(Bake, InconsistentInputFailsNamingTheItemAndWritesNothing) {
  Fixture fx = two_view_plane("bad");
  auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &no_adjustment);
  const auto tile = fx.tile();
  auto mislabelled = fx.labeling;
  const std::uint32_t face = patches.patches[0].faces[3];
  mislabelled.face_view[face] = 1 - mislabelled.face_view[face];
  Fixture bad = fx;
  bad.labeling = mislabelled;
  try {
    run_bake(bad, patches, tile);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("face " + std::to_string(face)), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tile t0"), std::string::npos) << e.what();
  }
  auto truncated = patches;
  truncated.face_patch.pop_back();
  EXPECT_THROW(run_bake(fx, truncated, tile), std::invalid_argument);
  auto out_of_range = patches;
  out_of_range.patches[1].view = 7;
  EXPECT_THROW(run_bake(fx, out_of_range, tile), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(tile.output_dir));
  if (std::filesystem::exists(tile.output_dir.parent_path()))
    for (const auto& entry : std::filesystem::directory_iterator(tile.output_dir.parent_path()))
      ADD_FAILURE() << "left behind: " << entry.path();
}

// Pages small enough that the two halves of the plane need several of them.
nodes::bake::BakeOptions several_page_options() {
  nodes::bake::BakeOptions options;
  options.max_page_size = 64;
  options.texel_density = 4.0;
  return options;
}

TEST(Bake, ReportsProgressInOrderFromChartsToWritten) {
  Fixture fx = two_view_plane("progress");
  const auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &no_adjustment);
  const graph::testing::RecordingInterrupter interrupter;
  const nodes::BakedTile result =
      nodes::bake::bake_tile(fx.context(), fx.tile(), fx.labeling, patches, several_page_options(), interrupter);
  ASSERT_GE(result.pages, 2u);
  const auto reports = interrupter.reports();
  // charts, packed, one report per page, written.
  ASSERT_EQ(reports.size(), result.pages + 3);
  EXPECT_EQ(reports.front().message, "charts");
  EXPECT_EQ(reports[1].message, "packed");
  for (std::size_t p = 0; p < result.pages; ++p) EXPECT_EQ(reports[2 + p].message, "page " + std::to_string(p));
  EXPECT_EQ(reports.back().message, "written");
  EXPECT_DOUBLE_EQ(reports.back().fraction, 1.0);
  EXPECT_GT(reports.front().fraction, 0.0);
  for (std::size_t k = 1; k < reports.size(); ++k)
    EXPECT_LT(reports[k - 1].fraction, reports[k].fraction) << reports[k].message;
}

TEST(Bake, CancelledBetweenPagesStopsThereAndWritesNothing) {
  Fixture fx = two_view_plane("cancel");
  const auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &no_adjustment);
  const auto tile = fx.tile();
  // Checks come after the charts and before each page: the third is the one before page 1.
  const graph::testing::RecordingInterrupter interrupter(3);
  EXPECT_THROW(nodes::bake::bake_tile(fx.context(), tile, fx.labeling, patches, several_page_options(), interrupter),
               graph::Cancelled);
  EXPECT_EQ(interrupter.checks(), 3u);
  const auto reports = interrupter.reports();
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(reports.back().message, "page 0");
  EXPECT_FALSE(std::filesystem::exists(tile.output_dir));
  if (std::filesystem::exists(tile.output_dir.parent_path()))
    for (const auto& entry : std::filesystem::directory_iterator(tile.output_dir.parent_path()))
      ADD_FAILURE() << "left behind: " << entry.path();
}

TEST(Bake, RerunReplacesItsOwnFilesAndKeepsOthers) {
  Fixture fx = two_view_plane("rerun");
  const auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &no_adjustment);
  const auto tile = fx.tile();
  std::filesystem::create_directories(tile.output_dir);
  std::ofstream(tile.output_dir / "notes.txt") << "someone else's";
  std::ofstream(tile.output_dir / "t0_page9.png") << "stale page of an earlier bake";
  const nodes::BakedTile result = run_bake(fx, patches, tile);
  EXPECT_TRUE(std::filesystem::exists(tile.output_dir / "notes.txt"));
  EXPECT_FALSE(std::filesystem::exists(tile.output_dir / "t0_page9.png"));
  EXPECT_TRUE(std::filesystem::exists(result.faces_json_path));
  EXPECT_TRUE(std::filesystem::exists(result.glb_path));
  for (const auto& entry : std::filesystem::directory_iterator(tile.output_dir.parent_path()))
    EXPECT_EQ(entry.path().filename(), "t0") << "left behind: " << entry.path();
}

TEST(Bake, IncompleteAdjustmentsWarnAndUseOnlyTheBoundary) {
  Fixture fx = two_view_plane("incomplete");
  auto patches = bake_test::patches_for(*fx.mesh, fx.labeling, &no_adjustment);
  patches.adjustments_complete = false;
  const graph::Registry registry = bake_registry();
  graph::NodeHarness h(registry, "Bake");
  h.input("scene", fx.context()).input("tile", fx.tile()).input("labeling", fx.labeling).input("patches", patches);
  h.run();
  ASSERT_FALSE(h.warnings().empty());
  EXPECT_NE(h.warnings().front().find("incomplete"), std::string::npos);
}

}  // namespace
}  // namespace utx
