#pragma once
// A textured result as any tool writes it: OBJ + MTL + texture images. Only what scoring needs
// is kept: triangles, per-corner UVs, and one texture per material (linear RGB).

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scene/image_store.h"
#include "scene/mesh.h"

namespace utx::eval {

class ResultError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // names the file, the line or item, and the problem
};

struct Texture {
  std::filesystem::path path;
  scene::ImageRegion image;  // linear RGB, whole image
  int width() const { return image.rect().width(); }
  int height() const { return image.rect().height(); }
  // OBJ convention: v up, texel i's centre at (i + 0.5) / size; bilinear, clamped at the edges.
  Eigen::Vector3f sample(const Eigen::Vector2f& uv) const;
};

struct TexturedMesh {
  std::filesystem::path obj_path;
  scene::TriangleMesh mesh;
  std::vector<std::array<Eigen::Vector2f, 3>> face_uv;  // per triangle; zero when the face has none
  std::vector<int> face_texture;                        // index into textures, -1 = untextured
  // Per triangle: 1 where the face has texels but no photo behind them (utexgen's sidecar lists
  // such filled faces; other tools' results have none). Empty until mark_filled_faces.
  std::vector<std::uint8_t> face_filled;
  std::vector<std::size_t> source_face;                 // OBJ face (line order) each triangle came from
  std::size_t obj_faces = 0;
  std::vector<Texture> textures;
};

// Reads an OBJ with its MTL files and map_Kd textures (polygons are fanned into triangles).
// Vertices are read in double and kept relative to `origin` (the scene's local origin: the OBJ is
// in the user's frame, the scene's cameras in the local one).
TexturedMesh load_textured_obj(const std::filesystem::path& obj, const scene::ImageStore& images,
                               const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

// A folder written by `utexgen run` (it holds run.json): the OBJ of every tile the run recorded
// as done or skipped (RESULT/tiles/<id>/<id>.obj); one laid out as a utexgen output without
// run.json is refused (eval/run_record.h). Any other folder: every *.obj under it but in hidden
// folders or with temporary names. Sorted.
std::vector<std::filesystem::path> find_obj_files(const std::filesystem::path& folder);

// The ids of `scene_tiles` without a result recorded in folder/run.json; empty for a folder
// without run.json.
std::vector<std::string> tiles_without_result(const std::filesystem::path& folder, const std::vector<std::string>& scene_tiles);

}  // namespace utx::eval
