// End to end through the `utexgen` binary, as a user runs it: synth -> run -> eval on the tiny
// synthetic survey, and tile -> run -> eval --holdout on the real brighton_beach_1000 scene.
// Thresholds are quality bars, not golden bytes.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kBinary = fs::path(UTEXGEN_BINARY_DIR) / "bin" / "utexgen";
const fs::path kSource = fs::path(UTEXGEN_SOURCE_DIR);

int utexgen(const std::string& args, const fs::path& log) {
  const std::string command = kBinary.string() + " " + args + " >" + log.string() + " 2>&1";
  const int rc = std::system(command.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

json read_json(const fs::path& file) { return json::parse(read_text(file)); }

// One folder per test binary run, shared by the tests below (synth once, run twice).
class TinySurvey : public ::testing::Test {
 protected:
  static fs::path root() { return fs::temp_directory_path() / ("utexgen_e2e_" + std::to_string(::getpid())); }
  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(root());
    ASSERT_EQ(utexgen("synth --preset tiny --seed 7 --out " + (root() / "scene").string(), root() / "synth.log"), 0)
        << read_text(root() / "synth.log");
  }
  static void TearDownTestSuite() { fs::remove_all(root()); }

  static json run_and_eval(const std::string& pipeline, const std::string& name) {
    const fs::path out = root() / name;
    const int rc = utexgen("run " + (kSource / "pipelines" / pipeline).string() + " --scene " + (root() / "scene").string() +
                               " --out " + out.string() + " --progress none",
                           root() / (name + "_run.log"));
    EXPECT_EQ(rc, 0) << read_text(root() / (name + "_run.log"));
    const int eval_rc = utexgen("eval --scene " + (root() / "scene").string() + " --result " + out.string(),
                                root() / (name + "_eval.log"));
    EXPECT_EQ(eval_rc, 0) << read_text(root() / (name + "_eval.log"));
    return read_json(out / "eval" / "eval.json");
  }
};

TEST_F(TinySurvey, DefaultPipelineTexturesEveryTileFaithfully) {
  const json eval = run_and_eval("ci.json", "default");
  const fs::path out = root() / "default";
  const json run = read_json(out / "run.json");
  EXPECT_TRUE(run["ok"].get<bool>());
  ASSERT_EQ(run["tiles"].size(), 4u);
  for (const auto& tile : run["tiles"]) {
    const std::string id = tile["tile"];
    for (const std::string suffix : {".obj", ".mtl", ".glb", ".faces.json"})
      EXPECT_TRUE(fs::exists(out / "tiles" / id / (id + suffix))) << id << suffix;
  }
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));

  EXPECT_GT(eval["coverage"].get<double>(), 0.95);
  EXPECT_GT(eval["psnr"].get<double>(), 24.0);
  EXPECT_LT(eval["gross_error_rate"].get<double>(), 0.06);
  EXPECT_LT(eval["faces"]["visibility_error_rate"].get<double>(), 0.005);
  EXPECT_LT(eval["faces"]["occluder_rate"].get<double>(), 0.01);
}

TEST_F(TinySurvey, RerunSkipsUnchangedTilesAndRedoesChangedOnes) {
  const fs::path out = root() / "rerun";
  const std::string base = "run " + (kSource / "pipelines" / "ci.json").string() + " --scene " +
                           (root() / "scene").string() + " --out " + out.string() + " --progress none --no-report";
  ASSERT_EQ(utexgen(base, root() / "rerun1.log"), 0) << read_text(root() / "rerun1.log");
  const auto obj = out / "tiles" / "0_0" / "0_0.obj";
  const auto first_write = fs::last_write_time(obj);

  ASSERT_EQ(utexgen(base, root() / "rerun2.log"), 0) << read_text(root() / "rerun2.log");
  const json second = read_json(out / "run.json");
  for (const auto& tile : second["tiles"]) EXPECT_EQ(tile["status"], "skipped") << tile["tile"];
  EXPECT_EQ(fs::last_write_time(obj), first_write);

  // A changed parameter changes every tile's key.
  ASSERT_EQ(utexgen(base + " --set bake.padding=3", root() / "rerun3.log"), 0) << read_text(root() / "rerun3.log");
  const json third = read_json(out / "run.json");
  for (const auto& tile : third["tiles"]) EXPECT_NE(tile["status"], "skipped") << tile["tile"];
}

TEST_F(TinySurvey, DefaultBeatsTheTileLocalBaselineAtTileBorders) {
  const json ours = run_and_eval("ci.json", "ours");
  const json baseline = run_and_eval("tile_local.json", "baseline");
  EXPECT_LE(ours["faces"]["visibility_error_rate"].get<double>(), baseline["faces"]["visibility_error_rate"].get<double>());
  EXPECT_LT(ours["seams"]["jump_excess"].get<double>(), baseline["seams"]["jump_excess"].get<double>());
}

TEST_F(TinySurvey, BadPipelineIsRejectedBeforeAnyWork) {
  const fs::path bad = root() / "bad.json";
  std::ofstream(bad) << R"({"nodes": {"bake": {"type": "Bake", "params": {"texel_densty": 1}}}})";
  const fs::path out = root() / "bad_out";
  EXPECT_EQ(utexgen("run " + bad.string() + " --scene " + (root() / "scene").string() + " --out " + out.string(),
                    root() / "bad.log"),
            2);
  const std::string log = read_text(root() / "bad.log");
  EXPECT_NE(log.find("texel_densty"), std::string::npos) << log;
  EXPECT_NE(log.find("texel_density"), std::string::npos) << log;  // the did-you-mean
  EXPECT_FALSE(fs::exists(out / "tiles"));
}

// The real drone scene, cut into 2x2 tiles; every 3rd photo (6 of 18) held out and used as the
// yardstick. Measured over all three folds: the default (gain model) is 0.05-0.91 dB above
// tile_local (the earlier every-6th protocol scored only 3 photos, too few: one fold of six was
// 0.1 dB below).
TEST(BrightonBeach, DefaultScoresAboveTileLocalOnHeldOutPhotos) {
  const fs::path root = fs::temp_directory_path() / ("utexgen_brighton_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path data = fs::path(UTEXGEN_TEST_DATA_DIR) / "brighton_beach_1000";
  ASSERT_EQ(utexgen("tile --mesh " + (data / "mesh_odm_laz_25cm_enu.ply").string() + " --grid 2x2 --scene " +
                        (data / "model_txt").string() + " --images " + (data / "images").string() + " --out " +
                        (root / "scene").string(),
                    root.string() + "_tile.log"),
            0)
      << read_text(root.string() + "_tile.log");
  json psnr;
  for (const std::string pipeline : {"ci.json", "tile_local.json"}) {
    const fs::path out = root / pipeline;
    ASSERT_EQ(utexgen("run " + (kSource / "pipelines" / pipeline).string() + " --scene " + (root / "scene").string() +
                          " --out " + out.string() + " --holdout 3 --progress none --no-report",
                      root.string() + "_run.log"),
              0)
        << read_text(root.string() + "_run.log");
    ASSERT_EQ(utexgen("eval --holdout 3 --scene " + (root / "scene").string() + " --result " + out.string(),
                      root.string() + "_eval.log"),
              0)
        << read_text(root.string() + "_eval.log");
    const json eval = read_json(out / "eval" / "eval.json");
    EXPECT_GT(eval["coverage"].get<double>(), 0.3) << pipeline;  // no mesh over the forest strip
    psnr[pipeline] = eval["psnr"];
  }
  EXPECT_GT(psnr["ci.json"].get<double>(), psnr["tile_local.json"].get<double>()) << psnr.dump();
  fs::remove_all(root);
  fs::remove(root.string() + "_tile.log");
  fs::remove(root.string() + "_run.log");
  fs::remove(root.string() + "_eval.log");
}

}  // namespace
