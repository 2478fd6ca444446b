#include "nodes/coarse_visibility/testing/visibility_test_scene.h"

#include <atomic>
#include <stdexcept>
#include <unistd.h>

#include <Eigen/Geometry>

#include "scene/image_store.h"

namespace utx::nodes::testing {

scene::Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                      int width, int height, double focal) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(up).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d r;
  r.row(0) = right;
  r.row(1) = down;
  r.row(2) = forward;
  scene::Intrinsics in;
  in.model = scene::CameraModel::Pinhole;
  in.width = width;
  in.height = height;
  in.fx = in.fy = focal;
  in.cx = width / 2.0;
  in.cy = height / 2.0;
  return scene::Camera(in, r, -r * eye);
}

scene::TriangleMesh horizontal_plane(double x0, double x1, double y0, double y1, double z, int n) {
  scene::TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices.emplace_back(float(x0 + (x1 - x0) * i / n), float(y0 + (y1 - y0) * j / n), float(z));
  auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

scene::TriangleMesh wall_x(double x, double y0, double y1, double z0, double z1, int n, bool facing_minus_x) {
  scene::TriangleMesh m;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      m.vertices.emplace_back(float(x), float(y0 + (y1 - y0) * j / n), float(z0 + (z1 - z0) * k / n));
  auto id = [n](int j, int k) { return static_cast<std::uint32_t>(k * (n + 1) + j); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      // (y, z) counter-clockwise seen from +x gives normal +x.
      if (!facing_minus_x) {
        m.faces.push_back({id(j, k), id(j + 1, k), id(j + 1, k + 1)});
        m.faces.push_back({id(j, k), id(j + 1, k + 1), id(j, k + 1)});
      } else {
        m.faces.push_back({id(j, k), id(j + 1, k + 1), id(j + 1, k)});
        m.faces.push_back({id(j, k), id(j, k + 1), id(j + 1, k + 1)});
      }
    }
  return m;
}

scene::TriangleMesh merge(const std::vector<scene::TriangleMesh>& parts) {
  scene::TriangleMesh out;
  for (const auto& p : parts) {
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), p.vertices.begin(), p.vertices.end());
    for (const auto& f : p.faces) out.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  }
  return out;
}

scene::Box3 box(double x0, double y0, double z0, double x1, double y1, double z1) {
  scene::Box3 b;
  b.extend(Eigen::Vector3d(x0, y0, z0));
  b.extend(Eigen::Vector3d(x1, y1, z1));
  return b;
}

TestScene::TestScene() {
  static std::atomic<int> counter{0};
  dir_ = std::filesystem::temp_directory_path() /
         ("utexgen_visibility_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
  scene_->root = dir_;
}

TestScene::~TestScene() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

void TestScene::add_view(const std::string& name, const scene::Camera& camera) {
  scene_->views.push_back(scene::View{name, dir_ / (name + ".png"), camera});
}

void TestScene::add_tile(const std::string& id, const scene::TriangleMesh& mesh, const scene::Box3& b) {
  const std::filesystem::path path = dir_ / (id + ".ply");
  scene::save_ply(mesh, path);
  scene_->tiles.push_back(scene::Tile{id, path, b, {}});
}

SceneContext TestScene::context() {
  if (!images_) images_ = std::make_shared<scene::ImageStore>();
  return SceneContext{scene_, images_, dir_ / "global"};
}

TileInput TestScene::tile(const std::string& id) {
  for (const scene::Tile& t : scene_->tiles)
    if (t.id == id) {
      TileInput in;
      in.id = id;
      in.tile = &t;
      in.mesh = std::make_shared<const scene::TriangleMesh>(scene_->load_tile_mesh(t));
      for (std::size_t v = 0; v < scene_->views.size(); ++v) in.views.push_back(static_cast<std::uint32_t>(v));
      in.output_dir = dir_ / "tiles" / id;
      return in;
    }
  throw std::invalid_argument("TestScene: no tile " + id);
}

}  // namespace utx::nodes::testing
