#pragma once
// Exact ray casting against triangle meshes with Embree. Embree headers stay in raycaster.cpp.
// Queries are thread-safe; each thread that calls them gets flush-to-zero/denormals-are-zero set.

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "scene/mesh.h"

namespace utx::scene {

struct RayHit {
  float t = std::numeric_limits<float>::infinity();
  std::uint32_t mesh = UINT32_MAX;  // index of the mesh in the order it was added
  std::uint32_t face = UINT32_MAX;  // face index within that mesh
  float u = 0, v = 0;               // barycentrics of vertices 1 and 2 of the face
  bool hit() const { return face != UINT32_MAX; }
};

class RayCaster {
 public:
  RayCaster();
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // Copies the geometry; returns the mesh index used in RayHit::mesh. Call commit() after the last.
  std::uint32_t add_mesh(const TriangleMesh& mesh);
  void commit();

  RayHit intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_near = 0,
                   float t_far = std::numeric_limits<float>::infinity()) const;
  bool occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_near = 0,
                float t_far = std::numeric_limits<float>::infinity()) const;

  // Many rays at once (Embree's stream API); arrays of equal length.
  void intersect_many(const std::vector<Eigen::Vector3f>& origins, const std::vector<Eigen::Vector3f>& directions,
                      float t_near, float t_far, std::vector<RayHit>& hits) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace utx::scene
