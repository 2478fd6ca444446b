#pragma once
// Hand-made scenes for the visibility node tests: planes, walls and look-at cameras written to a
// temporary folder as real tile files, so DepthRender and SceneIndex stream them like a real run.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/common/run_inputs.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace utx::nodes::testing {

// 200 x 150 pinhole photo, focal length 200 px, at `eye` looking at `target`; `up` picks the roll.
scene::Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                      const Eigen::Vector3d& up = Eigen::Vector3d::UnitY(), int width = 200, int height = 150,
                      double focal = 200);

// Horizontal grid of n x n quads at height z over [x0, x1] x [y0, y1], normals +z.
scene::TriangleMesh horizontal_plane(double x0, double x1, double y0, double y1, double z, int n);
// Vertical wall in the plane x = x, over [y0, y1] x [z0, z1], normal +x (or -x if facing_minus_x).
scene::TriangleMesh wall_x(double x, double y0, double y1, double z0, double z1, int n, bool facing_minus_x = false);
scene::TriangleMesh merge(const std::vector<scene::TriangleMesh>& parts);

class TestScene {
 public:
  TestScene();  // a fresh temporary folder
  ~TestScene();
  TestScene(const TestScene&) = delete;
  TestScene& operator=(const TestScene&) = delete;

  void add_view(const std::string& name, const scene::Camera& camera);
  // Writes the mesh to <dir>/<id>.ply; the tile's box is `box` (the region the tile stands for).
  void add_tile(const std::string& id, const scene::TriangleMesh& mesh, const scene::Box3& box);

  // Valid after the last add_*.
  SceneContext context();
  TileInput tile(const std::string& id);  // mesh loaded back from its file, all views
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::shared_ptr<scene::Scene> scene_ = std::make_shared<scene::Scene>();
  std::shared_ptr<scene::ImageStore> images_;
};

scene::Box3 box(double x0, double y0, double z0, double x1, double y1, double z1);

}  // namespace utx::nodes::testing
