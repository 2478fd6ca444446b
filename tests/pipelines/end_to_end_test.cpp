// End to end through the `utexgen` binary, as a user runs it: synth -> run -> eval on the tiny
// synthetic survey, and tile -> run -> eval --holdout on the real brighton_beach_1000 scene.
// Thresholds are quality bars, not golden bytes.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/pipelines/utexgen_command.h"
#include <OpenImageIO/imageio.h>

#include "scene/mesh.h"

namespace fs = std::filesystem;
using nlohmann::json;
namespace scene = utx::scene;

namespace {

const fs::path& kBinary = utx::test::utexgen_path();
const fs::path kSource = fs::path(UTEXGEN_SOURCE_DIR);

using utx::test::read_json;
using utx::test::read_text;
using utx::test::utexgen;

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

namespace {

// The JSON chunk of a .glb.
json glb_json(const fs::path& glb) {
  std::ifstream in(glb, std::ios::binary);
  char header[20];
  in.read(header, 20);
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, header + 12, 4);
  std::string text(json_length, '\0');
  in.read(text.data(), json_length);
  return json::parse(text);
}

// Faces of every primitive of a .glb, from its JSON chunk (accessor counts of the indices).
std::size_t glb_faces(const fs::path& glb) {
  const json gltf = glb_json(glb);
  std::size_t faces = 0;
  for (const auto& mesh : gltf["meshes"])
    for (const auto& prim : mesh["primitives"]) faces += gltf["accessors"][prim["indices"].get<int>()]["count"].get<std::size_t>() / 3;
  return faces;
}

void leaves(const json& node, std::vector<std::string>& uris) {
  if (!node.contains("children")) uris.push_back(node["content"]["uri"]);
  else
    for (const auto& child : node["children"]) leaves(child, uris);
}

}  // namespace

namespace {

// A copy of the synthetic scene moved by `offset`, as a survey in projected (UTM) or Earth-centred
// coordinates arrives: camera translations t - R offset (COLMAP text, the quaternions kept as
// written), tile boxes moved, and the meshes rewritten with double coordinates (binary PLY for
// the first tile, ASCII for the others). The photos are shared.
void write_shifted_scene(const fs::path& from, const fs::path& to, const Eigen::Vector3d& offset) {
  fs::remove_all(to);
  fs::create_directories(to / "colmap");
  fs::create_directories(to / "tiles");
  fs::create_directory_symlink(fs::absolute(from / "images"), to / "images");
  fs::copy_file(from / "scene.json", to / "scene.json");
  fs::copy_file(from / "colmap" / "cameras.txt", to / "colmap" / "cameras.txt");
  std::ifstream images(from / "colmap" / "images.txt");
  std::ofstream shifted_images(to / "colmap" / "images.txt");
  std::string line;
  while (std::getline(images, line)) {
    std::istringstream fields(line);
    std::vector<std::string> f{std::istream_iterator<std::string>(fields), std::istream_iterator<std::string>()};
    if (line.empty() || line[0] == '#' || f.size() != 10) {
      shifted_images << line << '\n';
      continue;
    }
    const Eigen::Quaterniond q(std::stod(f[1]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4]));
    const Eigen::Vector3d t(std::stod(f[5]), std::stod(f[6]), std::stod(f[7]));
    const Eigen::Vector3d moved = t - q.normalized().toRotationMatrix() * offset;
    std::ostringstream out;
    out.precision(17);
    out << f[0] << ' ' << f[1] << ' ' << f[2] << ' ' << f[3] << ' ' << f[4] << ' ' << moved.x() << ' ' << moved.y() << ' '
        << moved.z() << ' ' << f[8] << ' ' << f[9];
    shifted_images << out.str() << '\n';
  }
  json tiles = read_json(from / "tiles.json");
  bool binary = true;
  for (auto& tile : tiles["tiles"]) {
    for (const char* corner : {"min", "max"}) {
      for (int a = 0; a < 3; ++a) tile["box"][corner][a] = tile["box"][corner][a].get<double>() + offset[a];
      // The cells move with the boxes (a null side stays unbounded).
      for (int a = 0; a < 2; ++a)
        if (tile.contains("cell") && !tile["cell"][corner][a].is_null())
          tile["cell"][corner][a] = tile["cell"][corner][a].get<double>() + offset[a];
    }
    // Synth writes binary little-endian PLY: float x y z, then faces as uchar count + int indices.
    const std::string bytes = read_text(from / tile["mesh"].get<std::string>());
    const std::string end = "end_header\n";
    const std::size_t body = bytes.find(end) + end.size();
    const std::string header = bytes.substr(0, body);
    ASSERT_NE(header.find("property float x\nproperty float y\nproperty float z\nelement face"), std::string::npos) << header;
    const std::size_t vertices = std::stoul(header.substr(header.find("element vertex ") + 15));
    const std::size_t faces = std::stoul(header.substr(header.find("element face ") + 13));
    std::ofstream ply(to / tile["mesh"].get<std::string>(), std::ios::binary);
    ply << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\nelement vertex " << vertices
        << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << faces
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    ply.precision(17);
    for (std::size_t v = 0; v < vertices; ++v) {
      float p[3];
      std::memcpy(p, bytes.data() + body + 12 * v, 12);
      const double q[3] = {p[0] + offset.x(), p[1] + offset.y(), p[2] + offset.z()};
      if (binary) ply.write(reinterpret_cast<const char*>(q), sizeof q);
      else ply << q[0] << ' ' << q[1] << ' ' << q[2] << '\n';
    }
    const char* face_bytes = bytes.data() + body + 12 * vertices;
    if (binary) {
      ply.write(face_bytes, static_cast<std::streamsize>(13 * faces));
    } else {
      for (std::size_t f = 0; f < faces; ++f) {
        std::int32_t index[3];
        std::memcpy(index, face_bytes + 13 * f + 1, 12);
        ply << "3 " << index[0] << ' ' << index[1] << ' ' << index[2] << '\n';
      }
    }
    binary = false;
  }
  std::ofstream(to / "tiles.json") << tiles.dump(1);
}

std::vector<Eigen::Vector3d> obj_vertices(const fs::path& obj) {
  std::vector<Eigen::Vector3d> out;
  std::ifstream in(obj);
  std::string tag;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream fields(line);
    Eigen::Vector3d v;
    fields >> tag >> v.x() >> v.y() >> v.z();
    out.push_back(v);
  }
  return out;
}

// Per face of the tile mesh, the name of the photo that textures it ("" for none).
std::map<std::size_t, std::string> face_photos(const fs::path& faces_json) {
  const json j = read_json(faces_json);
  std::map<std::size_t, std::string> out;
  for (std::size_t i = 0; i < j["tile_face"].size(); ++i) {
    const int view = j["face_view"][i].get<int>();
    out[j["tile_face"][i].get<std::size_t>()] = view < 0 ? "" : j["views"][view].get<std::string>();
  }
  return out;
}

}  // namespace

// Float meshes are 0.25-0.5 m apart at 4,000 km: a survey in UTM or ECEF coordinates must still
// texture exactly as the same survey in a local frame, and come out in the coordinates it came in.
TEST_F(TinySurvey, SceneFarFromTheOriginTexturesAsTheSameSceneAtTheOrigin) {
  const std::string options = " --progress none --no-report";
  const fs::path near = root() / "near_origin";
  ASSERT_EQ(utexgen("run " + (kSource / "pipelines" / "ci.json").string() + " --scene " + (root() / "scene").string() +
                        " --out " + near.string() + options,
                    root() / "near_origin.log"),
            0)
      << read_text(root() / "near_origin.log");
  ASSERT_EQ(read_json(near / "run.json")["local_origin"], json::array({0.0, 0.0, 0.0}));
  const std::vector<std::pair<std::string, Eigen::Vector3d>> offsets = {{"utm", {500000, 4000000, 100}},
                                                                        {"ecef", {4.0e6, 3.0e5, 4.9e6}}};
  for (const auto& [name, offset] : offsets) {
    SCOPED_TRACE(name);
    const fs::path scene = root() / ("scene_" + name), out = root() / ("far_" + name);
    write_shifted_scene(root() / "scene", scene, offset);
    if (HasFatalFailure()) return;
    EXPECT_EQ(utexgen("info --scene " + scene.string(), root() / (name + "_info.log")), 0) << read_text(root() / (name + "_info.log"));
    ASSERT_EQ(utexgen("run " + (kSource / "pipelines" / "ci.json").string() + " --scene " + scene.string() + " --out " +
                          out.string() + options,
                      root() / (name + ".log")),
              0)
        << read_text(root() / (name + ".log"));
    const json run = read_json(out / "run.json");
    for (int a = 0; a < 3; ++a) EXPECT_EQ(run["local_origin"][a].get<double>(), offset[a]);
    for (const auto& tile : run["tiles"]) {
      const std::string id = tile["tile"];
      SCOPED_TRACE(id);
      EXPECT_EQ(face_photos(out / "tiles" / id / (id + ".faces.json")), face_photos(near / "tiles" / id / (id + ".faces.json")));
      std::size_t pages = 0;
      for (const auto& entry : fs::directory_iterator(near / "tiles" / id)) {
        if (entry.path().extension() != ".png") continue;
        ++pages;
        EXPECT_TRUE(read_text(entry.path()) == read_text(out / "tiles" / id / entry.path().filename()))
            << entry.path().filename() << " differs";
      }
      EXPECT_GT(pages, 0u);
      const std::vector<Eigen::Vector3d> expected = obj_vertices(near / "tiles" / id / (id + ".obj"));
      const std::vector<Eigen::Vector3d> written = obj_vertices(out / "tiles" / id / (id + ".obj"));
      ASSERT_EQ(written.size(), expected.size());
      double worst = 0;
      for (std::size_t v = 0; v < written.size(); ++v) worst = std::max(worst, (written[v] - offset - expected[v]).cwiseAbs().maxCoeff());
      EXPECT_LT(worst, 1e-3);
      // glTF is +Y up: the scene's (x, y, z) is (x, z, -y) there.
      const json node = glb_json(out / "tiles" / id / (id + ".glb"))["nodes"][0];
      ASSERT_TRUE(node.contains("translation"));
      EXPECT_EQ(node["translation"], json::array({offset.x(), offset.z(), -offset.y()}));
    }
    // The tileset's boxes are in the user's frame, around the same contents as near the origin.
    const json far_root = read_json(out / "3dtiles" / "tileset.json")["root"]["boundingVolume"]["box"];
    const json near_root = read_json(near / "3dtiles" / "tileset.json")["root"]["boundingVolume"]["box"];
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(far_root[a].get<double>() - offset[a], near_root[a].get<double>(), 1e-3);
    // Every content (per-tile levels and merged nodes) carries the origin, on every root node
    // (quantized contents: the tiles' nodes below it hold their grid's offset and step).
    std::vector<json> stack = {read_json(out / "3dtiles" / "tileset.json")["root"]};
    std::size_t contents = 0;
    while (!stack.empty()) {
      const json node = stack.back();
      stack.pop_back();
      const json gltf = glb_json(out / "3dtiles" / node["content"]["uri"].get<std::string>());
      ASSERT_FALSE(gltf["scenes"][0]["nodes"].empty());
      for (const auto& root_index : gltf["scenes"][0]["nodes"])
        EXPECT_EQ(gltf["nodes"][root_index.get<std::size_t>()].value("translation", json()),
                  json::array({offset.x(), offset.z(), -offset.y()}))
            << node["content"]["uri"];
      ++contents;
      for (const auto& child : node.value("children", json::array())) stack.push_back(child);
    }
    EXPECT_GT(contents, run["tiles"].size());
  }
}

TEST_F(TinySurvey, RunWritesATilesetOverExactlyTheRunsFacesAndItsViewer) {
  const fs::path out = root() / "tileset";
  const std::string base = "run " + (kSource / "pipelines" / "ci.json").string() + " --scene " +
                           (root() / "scene").string() + " --out " + out.string() + " --progress none --no-report";
  ASSERT_EQ(utexgen(base, root() / "tileset1.log"), 0) << read_text(root() / "tileset1.log");
  const json tileset = read_json(out / "3dtiles" / "tileset.json");
  EXPECT_EQ(tileset["asset"]["version"], "1.1");
  std::vector<std::string> uris;
  leaves(tileset["root"], uris);
  const json run = read_json(out / "run.json");
  std::size_t run_faces = 0, tileset_faces = 0;
  for (const auto& tile : run["tiles"]) {
    for (const auto& node : tile["nodes"])
      if (node["node"] == "bake") run_faces += node["stats"]["bake_delivered_faces"].get<std::size_t>();
  }
  ASSERT_EQ(uris.size(), run["tiles"].size());
  for (const auto& uri : uris) tileset_faces += glb_faces(out / "3dtiles" / uri);
  EXPECT_EQ(tileset_faces, run_faces);
  for (const char* file : {"index.html", "tileset_viewer.js", "three.min.js", "GLTFLoader.js", "OrbitControls.js"})
    EXPECT_TRUE(fs::exists(out / "viewer" / file)) << file;

  // Every tile unchanged: the tiles are skipped and the tileset's contents reused, none rewritten.
  const auto root_write = fs::last_write_time(out / "3dtiles" / "merged" / "r.glb");
  ASSERT_EQ(utexgen(base, root() / "tileset2.log"), 0) << read_text(root() / "tileset2.log");
  EXPECT_EQ(fs::last_write_time(out / "3dtiles" / "merged" / "r.glb"), root_write);
  const json second = read_json(out / "run.json");
  bool found = false;
  for (const auto& node : second["global_nodes"])
    if (node["node"] == "tileset") {
      found = true;
      EXPECT_EQ(node["stats"]["tileset_built"].get<double>(), 0.0);
      EXPECT_GT(node["stats"]["tileset_reused"].get<double>(), 0.0);
    }
  EXPECT_TRUE(found);
}

namespace {

// Cell lines of a tiles.json (x: axis 0, y: axis 1), finite sides only, without repeats.
std::vector<std::pair<int, double>> cell_lines(const fs::path& tiles_json) {
  std::vector<std::pair<int, double>> lines;
  const json tiles = read_json(tiles_json);
  for (const auto& tile : tiles["tiles"])
    for (const char* corner : {"min", "max"})
      for (int axis = 0; axis < 2; ++axis)
        if (!tile["cell"][corner][axis].is_null()) {
          const std::pair<int, double> line{axis, tile["cell"][corner][axis].get<double>()};
          if (std::find(lines.begin(), lines.end(), line) == lines.end()) lines.push_back(line);
        }
  return lines;
}

// Triangles whose x/y bounds reach within `margin` of the point set's strip, for brute force.
std::vector<std::array<Eigen::Vector3d, 3>> triangles_near(const scene::TriangleMesh& mesh, int axis, double line,
                                                           double margin) {
  std::vector<std::array<Eigen::Vector3d, 3>> out;
  for (const scene::Face& f : mesh.faces) {
    std::array<Eigen::Vector3d, 3> t{mesh.vertices[f[0]].cast<double>(), mesh.vertices[f[1]].cast<double>(),
                                     mesh.vertices[f[2]].cast<double>()};
    const double lo = std::min({t[0][axis], t[1][axis], t[2][axis]}), hi = std::max({t[0][axis], t[1][axis], t[2][axis]});
    if (hi >= line - margin && lo <= line + margin) out.push_back(t);
  }
  return out;
}

// How many of the triangles a vertical ray through (x, y) crosses (in x/y: the point lies inside
// the triangle's projection; walls, seen edge-on, are not crossed).
int vertical_hits(const std::vector<std::array<Eigen::Vector3d, 3>>& triangles, double x, double y) {
  int hits = 0;
  for (const auto& t : triangles) {
    const auto side = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return (b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x());
    };
    const double s0 = side(t[0], t[1]), s1 = side(t[1], t[2]), s2 = side(t[2], t[0]);
    if ((s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0)) ++hits;
  }
  return hits;
}

struct BorderRays {
  std::size_t rays = 0, mismatched = 0, doubled = 0, missing = 0;
};

// Vertical rays on a dense grid over the strip along every cell line: the delivered tiles together
// must be crossed as often as the source mesh of the tile whose cell the ray lies in.
BorderRays cast_border_rays(const fs::path& scene_dir, const fs::path& out) {
  const json tiles = read_json(scene_dir / "tiles.json");
  BorderRays result;
  for (const auto& [axis, line] : cell_lines(scene_dir / "tiles.json")) {
    const double margin = 1.5, step = 0.0731;  // metres; the step is no divisor of the synth grid
    std::vector<std::array<Eigen::Vector3d, 3>> delivered;
    std::vector<std::pair<json, std::vector<std::array<Eigen::Vector3d, 3>>>> sources;
    double lo_other = INFINITY, hi_other = -INFINITY;
    for (const auto& tile : tiles["tiles"]) {
      const std::string id = tile["id"];
      const auto part = triangles_near(scene::load_mesh(out / "tiles" / id / (id + ".obj")), axis, line, margin);
      delivered.insert(delivered.end(), part.begin(), part.end());
      sources.emplace_back(tile["cell"], triangles_near(scene::load_mesh(scene_dir / tile["mesh"].get<std::string>()),
                                                        axis, line, margin));
      lo_other = std::min(lo_other, tile["box"]["min"][1 - axis].get<double>());
      hi_other = std::max(hi_other, tile["box"]["max"][1 - axis].get<double>());
    }
    for (double across = line - margin + 0.013; across < line + margin; across += step)
      for (double along = lo_other + 0.5; along < hi_other - 0.5; along += step) {
        const double x = axis == 0 ? across : along, y = axis == 0 ? along : across;
        int expected = -1;
        for (const auto& [cell, triangles] : sources) {
          const auto bound = [&](const char* corner, int a, double unbounded) {
            return cell[corner][a].is_null() ? unbounded : cell[corner][a].get<double>();
          };
          if (x >= bound("min", 0, -INFINITY) && x < bound("max", 0, INFINITY) && y >= bound("min", 1, -INFINITY) &&
              y < bound("max", 1, INFINITY))
            expected = vertical_hits(triangles, x, y);
        }
        if (expected <= 0) continue;  // no source surface here (or a point on no cell)
        const int got = vertical_hits(delivered, x, y);
        ++result.rays;
        result.mismatched += got != expected ? 1 : 0;
        result.doubled += got > expected ? 1 : 0;
        result.missing += got < expected ? 1 : 0;
      }
  }
  return result;
}

}  // namespace

TEST_F(TinySurvey, DeliveredTilesCoverTheBorderStripOnceWhereTheirMeshesDiffer) {
  // synth jitters every tile's vertices on its own: in the shared band the two meshes differ, and
  // the tiles are cut at the cell line.
  for (const std::string overlap : {"drop", "keep"}) {
    const fs::path out = root() / ("delivery_" + overlap);
    ASSERT_EQ(utexgen("run " + (kSource / "pipelines" / "ci.json").string() + " --scene " + (root() / "scene").string() +
                          " --out " + out.string() + " --progress none --no-report --set bake.overlap=" + overlap,
                      root() / "delivery.log"),
              0)
        << read_text(root() / "delivery.log");
    const BorderRays rays = cast_border_rays(root() / "scene", out);
    ASSERT_GT(rays.rays, 10000u);
    if (overlap == "drop") {
      EXPECT_EQ(rays.mismatched, 0u) << rays.doubled << " rays cross a double layer, " << rays.missing << " a hole, of "
                                     << rays.rays;
      const json run = read_json(out / "run.json");
      std::size_t cut = 0;
      for (const auto& tile : run["tiles"])
        for (const auto& node : tile["nodes"])
          if (node["node"] == "bake") cut += node["stats"]["bake_cut_faces"].get<std::size_t>();
      EXPECT_GT(cut, 0u);
    } else {
      // The measure sees the double layer the overlap leaves.
      EXPECT_GT(rays.doubled, rays.rays / 10) << rays.rays;
    }
  }
}

TEST_F(TinySurvey, TilesCutByUtexgenTileDeliverEveryFaceOnce) {
  // `utexgen tile` copies the band's faces into both tiles: each must be delivered by one of them,
  // whole, and together they must be the mesh that was cut.
  const fs::path cut = root() / "cut";
  ASSERT_EQ(utexgen("tile --mesh " + (root() / "scene" / "truth" / "mesh.ply").string() + " --grid 2x2 --overlap 0.05 --scene " +
                        (root() / "scene" / "scene.json").string() + " --out " + cut.string(),
                    root() / "cut.log"),
            0)
      << read_text(root() / "cut.log");
  EXPECT_EQ(read_json(cut / "tiles.json")["overlap"], "copied");
  const fs::path out = root() / "cut_out";
  ASSERT_EQ(utexgen("run " + (kSource / "pipelines" / "ci.json").string() + " --scene " + cut.string() + " --out " +
                        out.string() + " --progress none --no-report",
                    root() / "cut_run.log"),
            0)
      << read_text(root() / "cut_run.log");
  using Key = std::array<float, 9>;  // a face by its corners' positions, smallest corner first
  const auto key = [](const scene::TriangleMesh& m, const scene::Face& f) {
    std::array<std::array<float, 3>, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = {m.vertices[f[k]].x(), m.vertices[f[k]].y(), m.vertices[f[k]].z()};
    const int first = static_cast<int>(std::min_element(c.begin(), c.end()) - c.begin());
    Key out;
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) out[3 * k + a] = c[(first + k) % 3][a];
    return out;
  };
  std::map<Key, int> source;
  const scene::TriangleMesh mesh = scene::load_mesh(root() / "scene" / "truth" / "mesh.ply");
  for (const auto& f : mesh.faces) ++source[key(mesh, f)];
  std::map<Key, int> delivered;
  std::size_t in_overlap = 0;
  const json tiles = read_json(cut / "tiles.json");
  for (const auto& tile : tiles["tiles"]) {
    const std::string id = tile["id"];
    const scene::TriangleMesh part = scene::load_mesh(cut / tile["mesh"].get<std::string>());
    const scene::TriangleMesh obj = scene::load_mesh(out / "tiles" / id / (id + ".obj"));
    in_overlap += part.num_faces();
    for (const auto& f : obj.faces) ++delivered[key(obj, f)];
  }
  ASSERT_GT(in_overlap, mesh.num_faces());  // the tiles do overlap
  std::size_t twice = 0, never = 0, foreign = 0;
  for (const auto& [k, n] : source) {
    const auto it = delivered.find(k);
    const int got = it == delivered.end() ? 0 : it->second;
    twice += got > n ? 1 : 0;
    never += got < n ? 1 : 0;
  }
  for (const auto& [k, n] : delivered) foreign += source.count(k) ? 0 : 1;
  EXPECT_EQ(twice, 0u);
  EXPECT_EQ(never, 0u);
  EXPECT_EQ(foreign, 0u);
}

namespace {

bool have_program(const std::string& name) { return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0; }

// The viewer's palette (viewer/tileset_viewer.js), as sRGB bytes.
const std::array<std::array<int, 3>, 12> kPalette = {{{0xe6, 0x19, 0x4b}, {0x3c, 0xb4, 0x4b}, {0xff, 0xe1, 0x19},
                                                      {0x43, 0x63, 0xd8}, {0xf5, 0x82, 0x31}, {0x91, 0x1e, 0xb4},
                                                      {0x46, 0xf0, 0xf0}, {0xf0, 0x32, 0xe6}, {0xbc, 0xf6, 0x0c},
                                                      {0xfa, 0xbe, 0xbe}, {0x00, 0x80, 0x80}, {0xe6, 0xbe, 0xff}}};
const std::array<int, 3> kBackground = {0x1e, 0x26, 0x30};

int colour_distance(const std::array<int, 3>& a, const std::array<int, 3>& b) {
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

// A served viewer: `utexgen view OUT --port 0` in the background, stopped by the destructor.
class ViewServer {
 public:
  explicit ViewServer(const fs::path& out, const fs::path& dir) : url_file_(dir / "view_url.txt"), pid_file_(dir / "view.pid") {
    fs::remove(url_file_);
    const std::string command = kBinary.string() + " view " + out.string() + " --port 0 >" + url_file_.string() + " 2>" +
                                (dir / "view.log").string() + " & echo $! >" + pid_file_.string();
    EXPECT_EQ(std::system(command.c_str()), 0);
    // The address is printed once the socket listens; give it up to 20 s to start.
    for (int i = 0; i < 1000 && url_.empty(); ++i) {
      const std::string text = read_text(url_file_);
      if (text.find('\n') != std::string::npos) url_ = text.substr(0, text.find('\n'));
      else std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ~ViewServer() {
    const std::string pid = read_text(pid_file_);
    if (!pid.empty()) std::system(("kill " + pid.substr(0, pid.find('\n')) + " 2>/dev/null").c_str());
  }
  const std::string& url() const { return url_; }

 private:
  fs::path url_file_, pid_file_;
  std::string url_;
};

std::string chromium(const fs::path& dir, const std::string& name, const std::string& mode, const std::string& url) {
  const fs::path profile = dir / ("profile_" + name);
  fs::remove_all(profile);
  const std::string command =
      "chromium --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --disable-default-apps --enable-logging=stderr --v=0 "
      "--user-data-dir=" + profile.string() + " --window-size=640,480 --virtual-time-budget=60000 " + mode + " '" + url +
      "' >" + (dir / (name + ".out")).string() + " 2>" + (dir / (name + ".err")).string();
  EXPECT_EQ(std::system(command.c_str()), 0) << read_text(dir / (name + ".err"));
  return read_text(dir / (name + ".err"));
}

}  // namespace

TEST_F(TinySurvey, ViewerDrawsTheTilesInAHeadlessBrowser) {
  if (!have_program("chromium")) GTEST_SKIP() << "chromium is not installed: the browser test is skipped";
  const fs::path out = root() / "browser";
  ASSERT_EQ(utexgen("run " + (kSource / "pipelines" / "ci.json").string() + " --scene " + (root() / "scene").string() +
                        " --out " + out.string() + " --progress none --no-report",
                    root() / "browser_run.log"),
            0)
      << read_text(root() / "browser_run.log");
  ViewServer server(out, root());
  ASSERT_FALSE(server.url().empty()) << read_text(root() / "view.log");

  // Headless virtual time does not wait for the page's fetch() and image decoding, so a capture
  // can come before the content has arrived: each capture is retried a few times until the page
  // says it is ready. An error stops at once.
  std::string dom, dom_log, status;
  const std::string status_tag = "<span id=\"status\">";
  for (int attempt = 0; attempt < 4; ++attempt) {
    dom_log = chromium(root(), "dom", "--dump-dom", server.url() + "?colour=tile");
    dom = read_text(root() / "dom.out");
    const auto at = dom.find(status_tag);
    status = at == std::string::npos ? "" : dom.substr(at + status_tag.size(), dom.find('<', at + status_tag.size()) - at - status_tag.size());
    if (status.starts_with("ready:") || status.starts_with("error")) break;
  }
  EXPECT_TRUE(status.starts_with("ready:")) << status << "\n" << dom.substr(0, 2000);
  EXPECT_EQ(dom_log.find("utexgen viewer:"), std::string::npos) << dom_log;  // the page's console.error lines
  EXPECT_EQ(dom_log.find("Uncaught"), std::string::npos) << dom_log;

  // Coloured by tile: the middle of the frame shows the scene in the tile colours, and the status
  // light (top left) is not red.
  const fs::path shot = root() / "tiles.png";
  std::vector<unsigned char> pixels;
  OIIO::ImageSpec spec;
  std::size_t error_light = 0, drawn = 0, in_palette = 0, middle = 0;
  std::string shot_log;
  for (int attempt = 0; attempt < 4 && error_light == 0 && drawn == 0; ++attempt) {
    fs::remove(shot);
    shot_log = chromium(root(), "shot", "--screenshot=" + shot.string(), server.url() + "?colour=tile");
    auto image = OIIO::ImageInput::open(shot.string());
    ASSERT_TRUE(image) << "no screenshot: " << shot_log;
    spec = image->spec();
    pixels.assign(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels, 0);
    ASSERT_TRUE(image->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, pixels.data()));
    const auto pixel = [&](int x, int y) {
      const std::size_t at = (static_cast<std::size_t>(y) * spec.width + x) * spec.nchannels;
      return std::array<int, 3>{pixels[at], pixels[at + 1], pixels[at + 2]};
    };
    error_light = drawn = in_palette = middle = 0;
    for (int y = 0; y < spec.height; ++y)
      for (int x = 0; x < spec.width; ++x) {
        const auto c = pixel(x, y);
        if (y < 80 && x < 300) {  // the panel
          error_light += colour_distance(c, {0xe0, 0x00, 0x00}) <= 3 ? 1 : 0;
          continue;
        }
        if (colour_distance(c, kBackground) <= 3) continue;
        ++drawn;
        bool tile_colour = false;
        for (const auto& p : kPalette) tile_colour = tile_colour || colour_distance(c, p) <= 3;
        in_palette += tile_colour ? 1 : 0;
        const bool centre = std::abs(x - spec.width / 2) < spec.width / 8 && std::abs(y - spec.height / 2) < spec.height / 8;
        middle += centre && tile_colour ? 1 : 0;
      }
  }
  EXPECT_EQ(error_light, 0u) << "the page shows an error";
  EXPECT_EQ(shot_log.find("Uncaught"), std::string::npos) << shot_log;
  const std::size_t total = static_cast<std::size_t>(spec.width) * spec.height;
  EXPECT_GT(drawn, total / 5) << "the scene covers too little of the frame";
  EXPECT_GT(in_palette, drawn * 9 / 10) << "drawn pixels are not the tile colours";
  EXPECT_GT(middle, total / 16 * 8 / 10) << "the middle of the frame is not the scene";
}
