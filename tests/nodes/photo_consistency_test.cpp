// PhotoConsistency on hand-made scenes: one triangle in front of cameras whose photos are written
// to a temporary folder, so every expected value can be worked out by hand.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "graph/harness.h"
#include "graph/registry.h"
#include "nodes/common/candidates.h"
#include "nodes/common/photo_scores.h"
#include "nodes/common/run_inputs.h"
#include "nodes/photo_consistency/color_outliers.h"
#include "nodes/photo_consistency/gradient_image.h"
#include "nodes/photo_consistency/projected_triangle.h"
#include "nodes/photo_consistency/register.h"
#include "scene/image_store.h"
#include "scene/image_write.h"

namespace utx::nodes {
namespace {

constexpr int kSize = 64;

// Looks along +z from the origin; a point at depth 10 with x = 0.5 lands 5 pixels right of centre.
scene::Camera front_camera() {
  scene::Intrinsics k;
  k.model = scene::CameraModel::Pinhole;
  k.width = k.height = kSize;
  k.fx = k.fy = 100;
  k.cx = k.cy = kSize / 2.0;
  return scene::Camera(k, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
}

// Projects to pixels (27, 27), (37, 27), (27, 37): a right triangle of area 50 px^2.
std::shared_ptr<scene::TriangleMesh> one_triangle(float depth = 10, float size = 1) {
  auto mesh = std::make_shared<scene::TriangleMesh>();
  mesh->vertices = {{-0.5f * size, -0.5f * size, depth}, {0.5f * size, -0.5f * size, depth}, {-0.5f * size, 0.5f * size, depth}};
  mesh->faces = {{0, 1, 2}};
  return mesh;
}

using PixelFn = std::function<Eigen::Vector3f(int x, int y)>;

class PhotoConsistencyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    register_photo_consistency(registry_);
    dir_ = std::filesystem::temp_directory_path() /
           ("utexgen_photo_consistency_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void add_view(const PixelFn& pixel) {
    std::vector<float> data(static_cast<std::size_t>(kSize) * kSize * 3);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const Eigen::Vector3f c = pixel(x, y);
        for (int ch = 0; ch < 3; ++ch) data[(static_cast<std::size_t>(y) * kSize + x) * 3 + ch] = c[ch];
      }
    scene::View view;
    view.name = "view" + std::to_string(scene_->views.size()) + ".exr";
    view.image_path = dir_ / view.name;
    view.camera = front_camera();
    scene::write_image(view.image_path, kSize, kSize, 3, data, scene::Encoding::LinearFloat);
    scene_->views.push_back(view);
  }
  void add_uniform_view(Eigen::Vector3f color) {
    add_view([color](int, int) { return color; });
  }
  // Five photos agree on a grey (with the small differences of real exposures); view 3 sees a red car.
  void add_five_agreeing_and_one_red() {
    const float greys[5][3] = {{0.40f, 0.41f, 0.39f}, {0.42f, 0.40f, 0.40f}, {0.39f, 0.40f, 0.42f},
                               {0.41f, 0.42f, 0.41f}, {0.40f, 0.39f, 0.40f}};
    for (int i = 0; i < 3; ++i) add_uniform_view(Eigen::Vector3f(greys[i][0], greys[i][1], greys[i][2]));
    add_uniform_view(Eigen::Vector3f(0.8f, 0.1f, 0.1f));
    for (int i = 3; i < 5; ++i) add_uniform_view(Eigen::Vector3f(greys[i][0], greys[i][1], greys[i][2]));
  }

  // Every face sees every view.
  Candidates all_candidates(std::size_t faces) const {
    Candidates c;
    c.face_offsets.push_back(0);
    for (std::size_t f = 0; f < faces; ++f) {
      for (std::uint32_t v = 0; v < scene_->views.size(); ++v) c.entries.push_back({v, PairStatus::Visible, 1, 10, 50});
      c.face_offsets.push_back(static_cast<std::uint32_t>(c.entries.size()));
    }
    return c;
  }

  const PhotoScores& run(graph::NodeHarness& h, std::shared_ptr<scene::TriangleMesh> mesh) {
    SceneContext ctx;
    ctx.scene = scene_;
    ctx.images = std::make_shared<scene::ImageStore>();
    TileInput tile;
    tile.id = "t";
    tile.mesh = mesh;
    const Candidates candidates = all_candidates(mesh->num_faces());
    h.input("scene", ctx).input("tile", tile).input("candidates", candidates).run();
    return h.output<PhotoScores>("scores");
  }

  graph::Registry registry_;
  std::filesystem::path dir_;
  std::shared_ptr<scene::Scene> scene_ = std::make_shared<scene::Scene>();
};

TEST_F(PhotoConsistencyTest, RejectsTheOneViewOfSixThatSeesADifferentColour) {
  add_five_agreeing_and_one_red();
  graph::NodeHarness h(registry_, "PhotoConsistency");
  const PhotoScores& s = run(h, one_triangle());
  ASSERT_EQ(s.outlier.size(), 6u);
  const std::vector<std::uint8_t> expected = {0, 0, 0, 1, 0, 0};
  EXPECT_EQ(s.outlier, expected);
  EXPECT_NEAR(s.mean_color[3].x(), 0.8f, 1e-5);
  EXPECT_NEAR(s.mean_color[0].y(), 0.41f, 1e-5);
  EXPECT_EQ(h.stats().at("outlier_pairs"), 1);
}

TEST_F(PhotoConsistencyTest, OriginalInclusiveStatisticsCannotRejectOneOfSix) {
  // Documents why leave_one_out is the default: with the view's own colour in the covariance its
  // Mahalanobis distance is bounded by 5/sqrt(6), far inside the threshold.
  add_five_agreeing_and_one_red();
  graph::NodeHarness h(registry_, "PhotoConsistency");
  h.param("leave_one_out", false);
  const PhotoScores& s = run(h, one_triangle());
  EXPECT_EQ(s.outlier, std::vector<std::uint8_t>(6, 0));
}

TEST_F(PhotoConsistencyTest, SwitchedOffTestKeepsEveryView) {
  add_five_agreeing_and_one_red();
  graph::NodeHarness h(registry_, "PhotoConsistency");
  h.param("outlier_test", false);
  const PhotoScores& s = run(h, one_triangle());
  EXPECT_EQ(s.outlier, std::vector<std::uint8_t>(6, 0));
}

TEST_F(PhotoConsistencyTest, TwoViewFaceKeepsBothEvenIfTheyDisagree) {
  add_uniform_view({0.4f, 0.4f, 0.4f});
  add_uniform_view({0.8f, 0.1f, 0.1f});
  graph::NodeHarness h(registry_, "PhotoConsistency");
  const PhotoScores& s = run(h, one_triangle());
  EXPECT_EQ(s.outlier, std::vector<std::uint8_t>(2, 0));
}

TEST_F(PhotoConsistencyTest, SharpViewScoresHigherThanBlurredView) {
  // A 2-pixel checkerboard (sharp) and its local average (the same photo out of focus).
  add_view([](int x, int y) { return Eigen::Vector3f::Constant(((x / 2 + y / 2) % 2) ? 0.8f : 0.2f); });
  add_uniform_view(Eigen::Vector3f::Constant(0.5f));
  graph::NodeHarness gradient(registry_, "PhotoConsistency");
  const PhotoScores& g = run(gradient, one_triangle());
  EXPECT_GT(g.quality[0], 10 * g.quality[1] + 1);
  EXPECT_EQ(g.quality[1], 0.0f);  // a flat image has no gradient

  graph::NodeHarness area(registry_, "PhotoConsistency");
  area.param("data_term", "area");
  const PhotoScores& a = run(area, one_triangle());
  EXPECT_NEAR(a.quality[0], 50.0f, 1e-3);  // (10 px)^2 / 2
  EXPECT_EQ(a.quality[0], a.quality[1]);   // the area term cannot tell them apart
}

TEST_F(PhotoConsistencyTest, GradientIntegralOfARampIsSlopeTimesCoveredPixels) {
  // Luminance rises by 0.01 per pixel to the right: Sobel magnitude 0.01 everywhere inside.
  add_view([](int x, int) { return Eigen::Vector3f::Constant(0.1f + 0.01f * x); });
  graph::NodeHarness h(registry_, "PhotoConsistency");
  const PhotoScores& s = run(h, one_triangle());
  // Pixel centres (i + 0.5, j + 0.5) of the triangle x >= 27, y >= 27, x + y < 64 (the hypotenuse
  // is half-open): i, j >= 27 and i + j <= 62, i.e. 9 + 8 + ... + 1 = 45 pixels.
  EXPECT_NEAR(s.quality[0], 45 * 0.01f, 1e-4);
}

TEST_F(PhotoConsistencyTest, SubPixelFaceUsesCentroidGradientTimesArea) {
  add_view([](int x, int) { return Eigen::Vector3f::Constant(0.1f + 0.01f * x); });
  graph::NodeHarness h(registry_, "PhotoConsistency");
  // Legs of 0.1 world units at depth 10: 1 px legs, area 0.5 px^2.
  const PhotoScores& s = run(h, one_triangle(10, 0.1f));
  EXPECT_NEAR(s.quality[0], 0.5f * 0.01f, 1e-5);
  EXPECT_GT(s.mean_color[0].x(), 0.0f);
}

TEST_F(PhotoConsistencyTest, FaceBehindTheCameraIsAnUnusableOutlier) {
  add_uniform_view(Eigen::Vector3f::Constant(0.5f));
  graph::NodeHarness h(registry_, "PhotoConsistency");
  const PhotoScores& s = run(h, one_triangle(-10));
  EXPECT_EQ(s.outlier[0], 1);
  EXPECT_EQ(s.quality[0], 0.0f);
  EXPECT_EQ(h.stats().at("unusable_pairs"), 1);
}

TEST_F(PhotoConsistencyTest, CandidateNamingAMissingViewIsAnErrorNamingIt) {
  add_uniform_view(Eigen::Vector3f::Constant(0.5f));
  SceneContext ctx{scene_, std::make_shared<scene::ImageStore>(), {}};
  TileInput tile;
  tile.mesh = one_triangle();
  Candidates c;
  c.face_offsets = {0, 1};
  c.entries = {{7, PairStatus::Visible, 1, 10, 50}};
  graph::NodeHarness h(registry_, "PhotoConsistency");
  h.input("scene", ctx).input("tile", tile).input("candidates", c);
  try {
    h.run();
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("view 7"), std::string::npos) << e.what();
  }
}

TEST_F(PhotoConsistencyTest, ResultsDoNotDependOnTheNumberOfThreads) {
  for (int v = 0; v < 8; ++v)
    add_view([v](int x, int y) { return Eigen::Vector3f(0.3f + 0.02f * v, 0.01f * ((x * 7 + y * 3 + v) % 13), 0.4f); });
  auto mesh = std::make_shared<scene::TriangleMesh>();
  for (int i = 0; i < 20; ++i) {
    const float x = -1.4f + 0.14f * i;
    const auto base = static_cast<std::uint32_t>(mesh->vertices.size());
    mesh->vertices.push_back({x, -1.0f, 10.0f});
    mesh->vertices.push_back({x + 0.14f, -1.0f, 10.0f});
    mesh->vertices.push_back({x, 1.0f, 10.0f + 0.1f * i});
    mesh->faces.push_back({base, base + 1, base + 2});
  }
  PhotoScores one, many;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    graph::NodeHarness h(registry_, "PhotoConsistency");
    one = run(h, mesh);
  }
  graph::NodeHarness h(registry_, "PhotoConsistency");
  many = run(h, mesh);
  EXPECT_EQ(one.quality, many.quality);
  EXPECT_EQ(one.outlier, many.outlier);
  ASSERT_EQ(one.mean_color.size(), many.mean_color.size());
  for (std::size_t e = 0; e < one.mean_color.size(); ++e) EXPECT_EQ(one.mean_color[e], many.mean_color[e]);
}

TEST_F(PhotoConsistencyTest, BandedSamplingEqualsOneWholeRegionRead) {
  // A photo taller than several read bands, a noisy texture and faces of every size (sub-pixel to
  // spanning bands, some partly outside the photo): the node's band-by-band sampling must give
  // exactly what one read of the tile's whole rectangle and a whole-region Sobel give.
  constexpr int w = 150, h = 230;
  scene::Intrinsics k;
  k.model = scene::CameraModel::Pinhole;
  k.width = w;
  k.height = h;
  k.fx = k.fy = 100;
  k.cx = w / 2.0;
  k.cy = h / 2.0;
  const scene::Camera camera(k, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  std::vector<float> data(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<float>((i * 2654435761u) % 1000) / 1000.0f;
  scene::View view;
  view.name = "big.exr";
  view.image_path = dir_ / view.name;
  view.camera = camera;
  scene::write_image(view.image_path, w, h, 3, data, scene::Encoding::LinearFloat);
  scene_->views.push_back(view);

  auto mesh = std::make_shared<scene::TriangleMesh>();
  const float sizes[] = {0.4f, 1.5f, 4.0f, 25.0f, 140.0f};  // pixels
  std::uint32_t seed = 12345;
  auto next = [&] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<float>(seed >> 8) / static_cast<float>(1u << 24);
  };
  for (int i = 0; i < 300; ++i) {
    const float size = sizes[i % 5];
    const float px = -20 + (w + 40) * next(), py = -20 + (h + 40) * next();
    const auto base = static_cast<std::uint32_t>(mesh->vertices.size());
    for (int c = 0; c < 3; ++c) {
      const float qx = px + size * (next() - 0.5f), qy = py + size * (next() - 0.5f);
      mesh->vertices.push_back({static_cast<float>((qx - k.cx) / k.fx * 10), static_cast<float>((qy - k.cy) / k.fy * 10), 10.0f});
    }
    mesh->faces.push_back({base, base + 1, base + 2});
  }

  graph::NodeHarness harness(registry_, "PhotoConsistency");
  harness.param("outlier_test", false);
  const PhotoScores& s = run(harness, mesh);

  // The reference: the tile's bounding rectangle (+1 pixel) read at once.
  std::vector<ProjectedTriangle> tris(mesh->num_faces());
  Eigen::AlignedBox2f bounds;
  for (std::size_t f = 0; f < tris.size(); ++f)
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector2d pixel;
      ASSERT_TRUE(camera.project(mesh->vertices[mesh->faces[f][c]].cast<double>(), pixel));
      tris[f].corners[c] = pixel.cast<float>();
      bounds.extend(tris[f].corners[c]);
    }
  auto to_pixel = [](float value, int size) { return static_cast<int>(std::clamp(value, 0.0f, static_cast<float>(size))); };
  const scene::PixelRect rect{to_pixel(std::floor(bounds.min().x()) - 1, w), to_pixel(std::floor(bounds.min().y()) - 1, h),
                              to_pixel(std::ceil(bounds.max().x()) + 1, w), to_pixel(std::ceil(bounds.max().y()) + 1, h)};
  scene::ImageStore images;
  const scene::ImageRegion region = images.read_rgb(view.image_path, rect);
  const scene::PixelRect& r = region.rect();
  std::vector<float> luminance(static_cast<std::size_t>(r.width()) * r.height());
  for (std::size_t p = 0; p < luminance.size(); ++p) luminance[p] = luminance_of(region.data().data() + 3 * p);
  const auto gradient_at = [&](int x, int y) {
    return sobel_magnitude(luminance.data(), r.width(), r.height(), x - r.x0, y - r.y0);
  };
  ASSERT_EQ(s.quality.size(), tris.size());
  int sub_pixel = 0, covered_faces = 0, unusable = 0;
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const float area = tris[f].area();
    double gradient_sum = 0;
    Eigen::Vector3d color_sum = Eigen::Vector3d::Zero();
    std::size_t covered = 0;
    if (area >= 1.0f)
      for_each_covered_pixel(tris[f], region.rect(), [&](int x, int y) {
        gradient_sum += gradient_at(x, y);
        color_sum += region.rgb(x, y).cast<double>();
        ++covered;
      });
    float quality = 0;
    Eigen::Vector3f color = Eigen::Vector3f::Zero();
    bool usable = true;
    if (covered > 0) {
      quality = static_cast<float>(gradient_sum);
      color = (color_sum / static_cast<double>(covered)).cast<float>();
      ++covered_faces;
    } else {
      const Eigen::Vector2f centroid = tris[f].centroid();
      const int x = static_cast<int>(std::floor(centroid.x())), y = static_cast<int>(std::floor(centroid.y()));
      usable = region.contains_pixel(x, y);
      if (usable) {
        quality = gradient_at(x, y) * std::min(area, 1.0f);
        color = region.rgb(x, y);
        ++sub_pixel;
      }
    }
    unusable += usable ? 0 : 1;
    EXPECT_EQ(s.quality[f], quality) << "face " << f;
    EXPECT_EQ(s.mean_color[f], color) << "face " << f;
    EXPECT_EQ(s.outlier[f], usable ? 0 : 1) << "face " << f;
  }
  EXPECT_GT(sub_pixel, 20);
  EXPECT_GT(covered_faces, 100);
  EXPECT_GT(unusable, 0);
}

// The outlier test alone, on colours given directly.
TEST(ColorOutliers, RejectsACarAmongTwelveViewsAndKeepsTheNoisyInliers) {
  std::vector<Eigen::Vector3f> colors;
  for (int i = 0; i < 11; ++i) colors.emplace_back(0.5f + 0.01f * ((i * 5) % 7 - 3), 0.45f + 0.01f * ((i * 3) % 5 - 2), 0.3f);
  colors.emplace_back(0.1f, 0.1f, 0.9f);
  const std::vector<std::uint8_t> usable(colors.size(), 1);
  const ColorOutlierResult r = find_color_outliers(colors, usable, {});
  std::vector<std::uint8_t> expected(12, 1);
  expected[11] = 0;
  EXPECT_EQ(r.inlier, expected);
}

TEST(ColorOutliers, UnusableViewsAreNeverInliers) {
  const std::vector<Eigen::Vector3f> colors(5, Eigen::Vector3f::Constant(0.5f));
  const std::vector<std::uint8_t> usable = {1, 1, 0, 1, 1};
  const ColorOutlierResult r = find_color_outliers(colors, usable, {});
  EXPECT_EQ(r.inlier, usable);
}

TEST(ProjectedTriangle, TwoTrianglesOfASquareCoverEachPixelOnce) {
  // The square [10, 14) x [20, 24) split along its diagonal: 16 pixel centres, each in one half.
  const ProjectedTriangle a{{Eigen::Vector2f(10, 20), Eigen::Vector2f(14, 20), Eigen::Vector2f(14, 24)}};
  const ProjectedTriangle b{{Eigen::Vector2f(10, 20), Eigen::Vector2f(14, 24), Eigen::Vector2f(10, 24)}};
  std::vector<int> hits(16, 0);
  const scene::PixelRect clip{0, 0, 100, 100};
  auto count = [&](int x, int y) {
    ASSERT_TRUE(x >= 10 && x < 14 && y >= 20 && y < 24) << x << "," << y;
    ++hits[(y - 20) * 4 + (x - 10)];
  };
  for_each_covered_pixel(a, clip, count);
  for_each_covered_pixel(b, clip, count);
  EXPECT_EQ(hits, std::vector<int>(16, 1));
}

TEST(ProjectedTriangle, ClipsToTheRectAndSurvivesHugeCoordinates) {
  const ProjectedTriangle t{{Eigen::Vector2f(-1e12f, -5), Eigen::Vector2f(1e12f, -5), Eigen::Vector2f(0, 1e12f)}};
  int n = 0;
  for_each_covered_pixel(t, scene::PixelRect{0, 0, 8, 4}, [&](int x, int y) {
    EXPECT_TRUE(x >= 0 && x < 8 && y >= 0 && y < 4);
    ++n;
  });
  EXPECT_EQ(n, 32);
}

}  // namespace
}  // namespace utx::nodes
