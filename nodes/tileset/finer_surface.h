#pragma once
// The textured faces of one tile at a finer level, looked up by position: what a coarser level's
// own atlas is baked from (rebake_level.h). A coarser surface lies within the simplifier's error
// of the finer one, so the colour for a point of it is the finer surface's colour at the nearest
// point of a face that faces the same way (a thin wall's other side never wins over it).
// Pages are sampled bilinearly after a 2 x 2 box filter, since a coarser texel covers about two
// of the finer level's texels each way.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nodes/tileset/lod_mesh.h"
#include "nodes/tileset/page_resample.h"

namespace utx::nodes::tileset {

class FinerSurface {
 public:
  // `primitives`: indices into mesh.primitives (one tile's). Decodes and halves the pages they use (takes
  // mesh.halved_pages where set); throws
  // std::runtime_error when one cannot be decoded.
  FinerSurface(const LodMesh& mesh, const std::vector<std::size_t>& primitives);

  std::size_t faces() const { return faces_.size(); }
  const std::array<Eigen::Vector3f, 3>& corners(std::uint32_t face) const { return faces_[face].corner; }
  const Eigen::Vector3f& normal(std::uint32_t face) const { return faces_[face].normal; }
  // Linear RGB of a face at barycentric weights (wa, wb, wc) of its corners.
  Eigen::Vector3f colour_on(std::uint32_t face, float wa, float wb, float wc) const;

  // Faces whose bounding boxes come within `margin` of `box`, each once, in `out` (cleared first).
  void faces_near(const Eigen::AlignedBox3f& box, float margin, std::vector<std::uint32_t>& out) const;

  struct Colour {
    Eigen::Vector3f linear = Eigen::Vector3f::Zero();
    float distance = 0;  // from the point to where the colour was taken
  };
  // Linear RGB at the point of `candidates` nearest to `point` among faces whose normal is within
  // 90° of `normal` (among all of them when none is). Untextured faces give Bake's grey.
  // `candidates` must not be empty. Any face nearer than the distance returned is among the
  // candidates when they are faces_near a box holding `point` with a margin at least that distance.
  // `hint`, the index into `candidates` of the face the last nearby point took, is tried first
  // (most others then fail on their box alone) and is set to this point's.
  Colour colour_near(const Eigen::Vector3f& point, const Eigen::Vector3f& normal,
                     const std::vector<std::uint32_t>& candidates, std::size_t& hint) const;

 private:
  struct Face {
    std::array<Eigen::Vector3f, 3> corner;
    std::array<Eigen::Vector2f, 3> uv;  // glTF texture coordinates
    Eigen::Vector3f normal;             // unit, or zero for a degenerate face
    Eigen::AlignedBox3f box;
    int page = -1;
  };
  Eigen::Vector3f page_colour(int page, const Eigen::Vector2f& uv) const;
  Eigen::Vector3i cell_of(const Eigen::Vector3f& point) const;  // clamped to the grid

  std::vector<Face> faces_;
  std::vector<DecodedPage> pages_;  // halved, indexed like LodMesh::pages (empty where unused)
  // A uniform grid over the faces' boxes: cell c holds cell_faces_[cell_start_[c], cell_start_[c + 1]).
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  float cell_ = 1;
  Eigen::Vector3i cells_ = Eigen::Vector3i::Ones();
  std::vector<std::uint32_t> cell_start_, cell_faces_;
};

}  // namespace utx::nodes::tileset
