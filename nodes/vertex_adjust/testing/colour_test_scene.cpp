#include "nodes/vertex_adjust/testing/colour_test_scene.h"

#include <atomic>
#include <system_error>

#include <unistd.h>

#include "scene/image_store.h"
#include "scene/image_write.h"

namespace utx::nodes::testing {

TempDir::TempDir(const std::string& prefix) {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          (prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

scene::TriangleMesh grid_mesh(int nx, int ny, double spacing, Eigen::Vector2d origin) {
  scene::TriangleMesh mesh;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      mesh.vertices.emplace_back(static_cast<float>(origin.x() + i * spacing),
                                 static_cast<float>(origin.y() + j * spacing), 0.0f);
  auto index = [nx](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      mesh.faces.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
      mesh.faces.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
    }
  return mesh;
}

scene::Camera down_camera(int width, int height, double focal, const Eigen::Vector3d& center) {
  scene::Intrinsics intrinsics;
  intrinsics.model = scene::CameraModel::Pinhole;
  intrinsics.width = width;
  intrinsics.height = height;
  intrinsics.fx = intrinsics.fy = focal;
  intrinsics.cx = 0.5 * width;
  intrinsics.cy = 0.5 * height;
  Eigen::Matrix3d rotation = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return scene::Camera(intrinsics, rotation, -rotation * center);
}

void write_photo(const std::filesystem::path& path, int width, int height, const PixelColour& colour) {
  std::vector<float> pixels(static_cast<std::size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const Eigen::Vector3f c = colour(x + 0.5, y + 0.5);
      for (int k = 0; k < 3; ++k) pixels[(static_cast<std::size_t>(y) * width + x) * 3 + k] = c[k];
    }
  scene::write_image(path, width, height, 3, pixels, scene::Encoding::LinearFloat);
}

PixelColour photo_of_plane(const scene::Camera& camera, PlanePaint paint) {
  return [camera, paint = std::move(paint)](double x, double y) {
    const scene::Intrinsics& k = camera.intrinsics();
    const Eigen::Vector3d direction =
        camera.rotation().transpose() * Eigen::Vector3d((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
    const double s = -camera.center().z() / direction.z();
    const Eigen::Vector3d world = camera.center() + s * direction;
    return paint(world.x(), world.y());
  };
}

std::shared_ptr<scene::Scene> make_scene(const std::filesystem::path& folder, const std::vector<scene::Camera>& cameras,
                                         const std::vector<PixelColour>& colours) {
  auto result = std::make_shared<scene::Scene>();
  result->root = folder;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    scene::View view;
    view.name = "view" + std::to_string(i) + ".exr";
    view.image_path = folder / view.name;
    view.camera = cameras[i];
    write_photo(view.image_path, cameras[i].width(), cameras[i].height(), colours[i]);
    result->views.push_back(std::move(view));
  }
  return result;
}

SceneContext scene_context(std::shared_ptr<scene::Scene> scene) {
  SceneContext context;
  context.images = std::make_shared<scene::ImageStore>();
  context.global_dir = scene->root;
  context.scene = std::move(scene);
  return context;
}

TileInput tile_input(std::string id, scene::TriangleMesh mesh, const scene::Scene& scene) {
  TileInput tile;
  tile.id = std::move(id);
  tile.mesh = std::make_shared<scene::TriangleMesh>(std::move(mesh));
  for (std::size_t v = 0; v < scene.views.size(); ++v) tile.views.push_back(static_cast<std::uint32_t>(v));
  tile.output_dir = scene.root / tile.id;
  return tile;
}

Candidates all_see(const scene::TriangleMesh& mesh, const std::vector<std::uint32_t>& views) {
  Candidates candidates;
  candidates.face_offsets.push_back(0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    for (std::uint32_t view : views) candidates.entries.push_back({view, PairStatus::Visible, 1.0f, 1.0f, 1.0f});
    candidates.face_offsets.push_back(static_cast<std::uint32_t>(candidates.entries.size()));
  }
  candidates.vertex_offsets.push_back(0);
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    for (std::uint32_t view : views) candidates.vertex_views.push_back(view);
    candidates.vertex_offsets.push_back(static_cast<std::uint32_t>(candidates.vertex_views.size()));
  }
  return candidates;
}

}  // namespace utx::nodes::testing
