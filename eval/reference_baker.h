#pragma once
// A deliberately simple texturer for tests and tools: every face gets its own square of texels
// (the triangle spans the lower-left half, corners at texel centres), each texel coloured by a
// callback at the surface point it maps to. With a true-colour callback this is the "perfect
// result" that scoring is checked against; with a photo-projection callback it is a baseline.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scene/mesh.h"

namespace utx::eval {

using SurfaceColour = std::function<Eigen::Vector3f(std::size_t face, const Eigen::Vector3d& point)>;

struct ReferenceBakeOptions {
  int texels_per_face = 8;  // side of each face's square
  int page_size = 2048;
  // Optional faces.json sidecar: the photo chosen per face (index into view_names, -1 = none).
  std::vector<std::string> view_names;
  std::vector<int> face_view;
  std::vector<std::size_t> filled_faces;  // faces the sidecar lists as filled without a photo
};

// Writes `<dir>/<id>.obj`, `<id>.mtl`, `<id>_page<N>.png` (and `<id>.faces.json` when face_view is set).
void bake_reference(const scene::TriangleMesh& mesh, const SurfaceColour& colour, const std::string& id,
                    const std::filesystem::path& dir, const ReferenceBakeOptions& options = {});

}  // namespace utx::eval
