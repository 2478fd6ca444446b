#pragma once
// Hand-made scenes for the colour nodes' tests and benchmarks: planar grid meshes seen by cameras
// looking straight down, photos written to a temporary folder as linear EXR.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/common/candidates.h"
#include "nodes/common/run_inputs.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace utx::nodes::testing {

// A fresh folder under the system temp dir, removed on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// (nx + 1) x (ny + 1) vertices on the plane z = 0 starting at `origin`; quad (i, j) becomes faces
// 2 * (j * nx + i) and 2 * (j * nx + i) + 1, counter-clockwise seen from +z. Vertex (i, j) has index
// j * (nx + 1) + i.
scene::TriangleMesh grid_mesh(int nx, int ny, double spacing, Eigen::Vector2d origin = Eigen::Vector2d::Zero());

// A pinhole camera at `center` looking down (-z), image x along world +x, image y along world -y.
scene::Camera down_camera(int width, int height, double focal, const Eigen::Vector3d& center);

using PixelColour = std::function<Eigen::Vector3f(double x, double y)>;  // at a pixel centre
void write_photo(const std::filesystem::path& path, int width, int height, const PixelColour& colour);

// The photo a pinhole camera without distortion takes of the plane z = 0 painted with
// `paint(X, Y)`.
using PlanePaint = std::function<Eigen::Vector3f(double X, double Y)>;
PixelColour photo_of_plane(const scene::Camera& camera, PlanePaint paint);

// Views named view<i>.exr in `folder`, one per camera, photo i from colours[i].
std::shared_ptr<scene::Scene> make_scene(const std::filesystem::path& folder, const std::vector<scene::Camera>& cameras,
                                         const std::vector<PixelColour>& colours);
SceneContext scene_context(std::shared_ptr<scene::Scene> scene);
TileInput tile_input(std::string id, scene::TriangleMesh mesh, const scene::Scene& scene);

// Every face and every vertex sees every view in `views`.
Candidates all_see(const scene::TriangleMesh& mesh, const std::vector<std::uint32_t>& views);

}  // namespace utx::nodes::testing
