// DecodePhotos: one copy per photo, reused by the next run while the photo is unchanged, made
// again for a photo that changed, cleaned of what the scene no longer has; the scene it passes on
// reads the photos' own pixels, and a photo it cannot decode is left to the tiles with a warning.

#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <OpenImageIO/imageio.h>

#include "graph/harness.h"
#include "nodes/common/run_inputs.h"
#include "nodes/decode_photos/register.h"
#include "scene/image_store.h"
#include "scene/image_write.h"
#include "scene/scene.h"

namespace utx::nodes {
namespace {

struct Folder {
  Folder() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() / ("utexgen_decode_photos_" + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~Folder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::filesystem::path path;
};

float value_at(int x, int y, int c, int seed) {
  return scene::srgb_to_linear(static_cast<float>((x * 5 + y * 11 + c * 71 + seed * 29) % 256) / 255.0f);
}

void write_photo(const std::filesystem::path& path, int seed) {
  std::vector<float> linear;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 120; ++x)
      for (int c = 0; c < 3; ++c) linear.push_back(value_at(x, y, c, seed));
  scene::write_image(path, 120, 90, 3, linear, scene::Encoding::Srgb8);
}

graph::Registry& registry() {
  static graph::Registry r = [] {
    graph::Registry reg;
    register_decode_photos(reg);
    return reg;
  }();
  return r;
}

// A scene of `names` (photos in ROOT/photos), a fresh image store each time, as each run has.
SceneContext scene_of(const std::filesystem::path& root, const std::vector<std::string>& names) {
  auto sc = std::make_shared<scene::Scene>();
  for (const auto& name : names) {
    scene::View v;
    v.name = name;
    v.image_path = root / "photos" / name;
    sc->views.push_back(v);
  }
  scene::ImageStore::Options options;
  options.strip_rows = 16;
  return SceneContext{sc, std::make_shared<scene::ImageStore>(options), root / "out" / "global", root / "out"};
}

struct Outcome {
  SceneContext scene;
  std::map<std::string, double> stats;
  std::vector<std::string> warnings;
};

Outcome run(const SceneContext& in, nlohmann::json keep_free_gib = 0.0, const std::string& impl = {}) {
  graph::NodeHarness h(registry(), "DecodePhotos", impl);
  h.param("keep_free_gib", keep_free_gib).input("scene", in).run();
  return {h.output<SceneContext>("scene"), h.stats(), h.warnings()};
}

std::filesystem::path copies(const std::filesystem::path& root) { return root / "out" / "global" / "photos"; }

std::size_t files_in(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

std::uintmax_t bytes_in(const std::filesystem::path& dir) {
  std::uintmax_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.file_size();
  return n;
}

void flip_byte(const std::filesystem::path& file, std::uint64_t offset) {
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(static_cast<std::streamoff>(offset));
  char byte = 0;
  io.read(&byte, 1);
  byte = static_cast<char>(byte ^ 0x5a);
  io.seekp(static_cast<std::streamoff>(offset));
  io.write(&byte, 1);
}

TEST(DecodePhotos, CompressedStripsCopyThePngsAndReadTheJpegStraightFromItsFile) {
  Folder f;
  std::filesystem::create_directories(f.path / "photos");
  const std::vector<std::string> names = {"a.png", "b.png", "c.jpg"};
  for (int i = 0; i < 3; ++i) write_photo(f.path / "photos" / names[i], i);

  const Outcome first = run(scene_of(f.path, names), 0.0, "compressed_strips");
  EXPECT_EQ(first.stats.at("photos"), 3);
  EXPECT_EQ(first.stats.at("decoded"), 2);
  EXPECT_EQ(first.stats.at("copies_used"), 2);
  EXPECT_EQ(first.stats.at("read_from_jpeg"), 1);
  EXPECT_TRUE(first.warnings.empty());
  EXPECT_EQ(files_in(copies(f.path)), 2u);
  EXPECT_EQ(first.stats.at("copy_bytes"), static_cast<double>(bytes_in(copies(f.path))));
  EXPECT_LT(first.stats.at("copy_bytes"), 2 * 120 * 90 * 3 / 4);  // deflated: far below the raw samples
  const scene::ImageRegion b = first.scene.images->read_rgb(f.path / "photos" / "b.png", {10, 70, 100, 90});
  for (int y = 70; y < 90; ++y)
    for (int x = 10; x < 100; ++x) ASSERT_FLOAT_EQ(b.pixel(x, y)[1], value_at(x, y, 1, 1)) << x << "," << y;
  const scene::ImageStore direct;
  EXPECT_EQ(first.scene.images->read_rgb(f.path / "photos" / "c.jpg").data(),
            direct.read_rgb(f.path / "photos" / "c.jpg").data());

  const Outcome second = run(scene_of(f.path, names), 0.0, "compressed_strips");
  EXPECT_EQ(second.stats.at("decoded"), 0);
  EXPECT_EQ(second.stats.at("copies_used"), 2);
  EXPECT_EQ(second.stats.at("recomputed"), 0);
}

TEST(DecodePhotos, ADamagedCompressedCopyIsNeverReadAndIsMadeAgain) {
  Folder f;
  std::filesystem::create_directories(f.path / "photos");
  write_photo(f.path / "photos" / "a.png", 3);
  run(scene_of(f.path, {"a.png"}), 0.0, "compressed_strips");
  const auto copy = std::filesystem::directory_iterator(copies(f.path))->path();
  flip_byte(copy, 64 + 5);  // in the first strip's deflated bytes, past the header: found when it is read

  const Outcome damaged = run(scene_of(f.path, {"a.png"}), 0.0, "compressed_strips");
  EXPECT_EQ(damaged.stats.at("copies_used"), 1);  // its header and table are in order
  const scene::ImageRegion all = damaged.scene.images->read_rgb(f.path / "photos" / "a.png");
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 120; ++x) ASSERT_FLOAT_EQ(all.pixel(x, y)[0], value_at(x, y, 0, 3)) << x << "," << y;
  EXPECT_FALSE(std::filesystem::exists(copy));  // removed when its strip failed

  const Outcome again = run(scene_of(f.path, {"a.png"}), 0.0, "compressed_strips");
  EXPECT_EQ(again.stats.at("decoded"), 1);
  EXPECT_TRUE(std::filesystem::exists(copy));

  flip_byte(copy, std::filesystem::file_size(copy) - 20);  // its checksum table: refused at once, made again
  const Outcome table = run(scene_of(f.path, {"a.png"}), 0.0, "compressed_strips");
  EXPECT_EQ(table.stats.at("decoded"), 1);
  ASSERT_EQ(table.warnings.size(), 1u);
  EXPECT_NE(table.warnings[0].find("checksum table; decoding the photo again"), std::string::npos) << table.warnings[0];
}

TEST(DecodePhotos, RawRowsCopyEveryPhotoAndSwitchingImplsReplacesTheCopies) {
  Folder f;
  std::filesystem::create_directories(f.path / "photos");
  const std::vector<std::string> names = {"a.png", "b.png", "c.jpg"};
  for (int i = 0; i < 3; ++i) write_photo(f.path / "photos" / names[i], i);
  std::filesystem::create_directories(copies(f.path));
  std::ofstream(copies(f.path) / "a.png.0123abcd.rows") << "a copy of an earlier version";

  const Outcome raw = run(scene_of(f.path, names), 0.0, "raw_rows");
  EXPECT_EQ(raw.stats.at("decoded"), 3);
  EXPECT_EQ(raw.stats.at("read_from_jpeg"), 0);
  EXPECT_EQ(raw.stats.at("copy_bytes"), 3 * (64 + 120 * 90 * 3 + 6 * 16 + 16));  // samples, table, trailer
  EXPECT_EQ(files_in(copies(f.path)), 3u);  // the earlier version's copy is gone
  const scene::ImageStore direct;
  EXPECT_EQ(raw.scene.images->read_rgb(f.path / "photos" / "c.jpg").data(),
            direct.read_rgb(f.path / "photos" / "c.jpg").data());

  const Outcome compressed = run(scene_of(f.path, names), 0.0, "compressed_strips");
  EXPECT_EQ(compressed.stats.at("decoded"), 2);  // the raw copies are not taken
  EXPECT_EQ(files_in(copies(f.path)), 2u);       // the JPEG's copy is gone
  EXPECT_TRUE(compressed.warnings.empty());
}

TEST(DecodePhotos, AProgressiveJpegGetsACompressedCopy) {
  Folder f;
  std::filesystem::create_directories(f.path / "photos");
  std::vector<float> linear;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 120; ++x)
      for (int c = 0; c < 3; ++c) linear.push_back(value_at(x, y, c, 4));
  auto out = OIIO::ImageOutput::create("p.jpg");
  OIIO::ImageSpec spec(120, 90, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("jpeg:progressive", 1);
  ASSERT_TRUE(out->open((f.path / "photos" / "p.jpg").string(), spec));
  std::vector<std::uint8_t> codes;
  for (float v : linear) codes.push_back(static_cast<std::uint8_t>(std::lround(scene::linear_to_srgb(v) * 255.0f)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, codes.data()));
  out->close();
  const Outcome r = run(scene_of(f.path, {"p.jpg"}));
  EXPECT_EQ(r.stats.at("decoded"), 1);
  EXPECT_EQ(r.stats.at("read_from_jpeg"), 0);
  const scene::ImageStore direct;
  EXPECT_EQ(r.scene.images->read_rgb(f.path / "photos" / "p.jpg").data(),
            direct.read_rgb(f.path / "photos" / "p.jpg").data());
}

TEST(DecodePhotos, CopiesAreFoundWhetherThePhotosAreNamedByAbsoluteOrRelativePaths) {
  Folder f;
  std::filesystem::create_directories(f.path / "photos");
  write_photo(f.path / "photos" / "a.png", 0);
  run(scene_of(f.path, {"a.png"}));
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(f.path);
  SceneContext relative = scene_of(f.path, {"a.png"});
  auto views = std::make_shared<scene::Scene>(*relative.scene);
  views->views[0].image_path = std::filesystem::path("photos") / "a.png";
  relative.scene = views;
  const Outcome again = run(relative);
  std::filesystem::current_path(before);
  EXPECT_EQ(again.stats.at("decoded"), 0);
  EXPECT_EQ(again.stats.at("copies_used"), 1);
}

TEST(DecodePhotos, AChangedPhotoIsDecodedAgainAndCopiesOfRemovedPhotosGo) {
  Folder f;
  std::filesystem::create_directories(f.path / "photos");
  for (const char* name : {"a.png", "b.png", "c.png"}) write_photo(f.path / "photos" / name, 0);
  run(scene_of(f.path, {"a.png", "b.png", "c.png"}));
  write_photo(f.path / "photos" / "b.png", 7);
  std::ofstream(copies(f.path) / "x.tmp123_4.strips") << "left by a killed run";

  const Outcome again = run(scene_of(f.path, {"a.png", "b.png"}));
  EXPECT_EQ(again.stats.at("decoded"), 1);
  EXPECT_EQ(again.stats.at("copies_used"), 2);
  EXPECT_EQ(files_in(copies(f.path)), 2u);  // c's copy and the temporary are gone
  const scene::ImageRegion b = again.scene.images->read_rgb(f.path / "photos" / "b.png", {0, 80, 120, 90});
  EXPECT_FLOAT_EQ(b.pixel(33, 85)[0], value_at(33, 85, 0, 7));
}

TEST(DecodePhotos, APhotoThatCannotBeDecodedIsLeftToTheTilesWithAWarning) {
  Folder f;
  std::filesystem::create_directories(f.path / "photos");
  write_photo(f.path / "photos" / "good.png", 0);
  std::ofstream(f.path / "photos" / "broken.png") << "not a png";
  const Outcome r = run(scene_of(f.path, {"good.png", "broken.png", "missing.png"}));
  EXPECT_EQ(r.stats.at("decoded"), 1);
  EXPECT_EQ(r.stats.at("copies_used"), 1);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE((r.warnings[0] + r.warnings[1]).find("broken.png"), std::string::npos);
  EXPECT_NE((r.warnings[0] + r.warnings[1]).find("missing.png"), std::string::npos);
  EXPECT_THROW(r.scene.images->read_rgb(f.path / "photos" / "broken.png"), scene::ImageError);
}

TEST(DecodePhotos, APhotoWithAnAlphaChannelIsUsedWithAWarningThatTheAlphaIsIgnored) {
  Folder f;
  std::filesystem::create_directories(f.path / "photos");
  write_photo(f.path / "photos" / "rgb.png", 0);
  std::vector<float> rgba;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 120; ++x) {
      for (int c = 0; c < 3; ++c) rgba.push_back(value_at(x, y, c, 1));
      rgba.push_back(x < 60 ? 0.0f : 1.0f);
    }
  scene::write_image(f.path / "photos" / "rgba.png", 120, 90, 4, rgba, scene::Encoding::Srgb8);
  for (int pass = 0; pass < 2; ++pass) {  // written, then found in order: both say it
    const Outcome r = run(scene_of(f.path, {"rgb.png", "rgba.png"}));
    EXPECT_EQ(r.stats.at("copies_used"), 2) << "pass " << pass;
    ASSERT_EQ(r.warnings.size(), 1u) << "pass " << pass;
    EXPECT_NE(r.warnings[0].find("rgba.png' has an alpha channel, which utexgen ignores"), std::string::npos) << r.warnings[0];
  }
}

TEST(DecodePhotos, NoCopyWouldLeaveLessThanTheFreeSpaceAsked) {
  Folder f;
  std::filesystem::create_directories(f.path / "photos");
  write_photo(f.path / "photos" / "a.png", 0);
  const Outcome r = run(scene_of(f.path, {"a.png"}), 1e6);  // a million GiB free: never
  EXPECT_EQ(r.stats.at("decoded"), 0);
  EXPECT_EQ(r.stats.at("left_for_space"), 1);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("keep_free_gib"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(files_in(copies(f.path)), 0u);
  EXPECT_FLOAT_EQ(r.scene.images->read_rgb(f.path / "photos" / "a.png", {5, 5, 6, 6}).pixel(5, 5)[2], value_at(5, 5, 2, 0));
}

}  // namespace
}  // namespace utx::nodes
