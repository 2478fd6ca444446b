#pragma once
// Small hand-made scenes for the Bake tests: planar surfaces in front of pinhole cameras, photos
// rendered analytically from a world-space pattern, and readers for what Bake writes (OBJ,
// sidecar) that are independent of Bake's own code.

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/common/labeling.h"
#include "nodes/common/run_inputs.h"
#include "nodes/common/texture_patches.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace utx::bake_test {

// Linear RGB pattern on the plane z = const, a few pixels per period so that half a texel of
// misregistration is clearly visible.
Eigen::Vector3f world_pattern(double x, double y);

// A fresh empty folder under the test binary's folder.
std::filesystem::path fresh_dir(const std::string& name);

// Pinhole camera at `center`, looking along +z, width x height, focal length f pixels.
scene::Camera camera_at(const Eigen::Vector3d& center, int width, int height, double f);

// Renders world_pattern on the plane z = plane_z seen by `camera` into an 8-bit sRGB PNG.
void render_photo(const scene::Camera& camera, double plane_z, const std::filesystem::path& path);

// A grid of nx x ny quads (two triangles each) spanning [x0, x1] x [y0, y1] at depth z.
scene::TriangleMesh plane_grid(int nx, int ny, double x0, double x1, double y0, double y1, double z);

// Appends `other` to `mesh` (vertex indices shifted).
void append_mesh(scene::TriangleMesh& mesh, const scene::TriangleMesh& other);

// Texture patches for a labeling: one patch per view holding all its faces (connectivity is not
// Bake's concern), adjustment = adjust(vertex position) for each vertex, complete.
nodes::TexturePatches patches_for(const scene::TriangleMesh& mesh, const nodes::Labeling& labeling,
                                  Eigen::Vector3f (*adjust)(const Eigen::Vector3f&));

struct ObjFile {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector2f> texcoords;
  std::vector<scene::Face> faces;
  std::vector<std::array<int, 3>> face_uv;  // -1 when the face has no texture coordinates
  std::vector<std::string> face_material;
  std::vector<std::pair<std::string, std::string>> material_maps;  // material -> map_Kd file
};
ObjFile read_obj(const std::filesystem::path& obj_path);

struct Sidecar {
  std::string tile;
  std::vector<std::string> views;
  std::vector<int> face_view;
  std::vector<std::uint32_t> tile_face;
  std::string adjustment_model;
  std::vector<int> face_adjustment;  // 3 per face, thousandths
};
Sidecar read_sidecar(const std::filesystem::path& path);

}  // namespace utx::bake_test
