#pragma once
// SceneIndex: a conservative occupancy grid (OpenVDB MaskGrid) over every tile mesh of a scene,
// answering "where does this segment first meet a surface?" for geometry outside the querying
// tile. A voxel is active when a triangle passes within half a voxel diagonal of its centre, so
// the index never misses an occluder; it may report one up to a voxel early or beside a surface
// (docs/visibility.md measures how often). OpenVDB stays in scene_index.cpp.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>

#include <Eigen/Core>

#include "core/atomic_file.h"
#include "scene/mesh.h"

namespace utx::scene {

class SceneIndexError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // message names the file and the problem
};

class SceneIndex {
 public:
  // Accumulates meshes one at a time, so the whole scene is never held in memory.
  class Builder {
   public:
    explicit Builder(double voxel_size);
    ~Builder();
    Builder(const Builder&) = delete;
    Builder& operator=(const Builder&) = delete;
    // Voxelises the mesh (in parallel) and merges it; the result does not depend on thread count
    // or on the order meshes are added (a union of voxel sets). `check_cancelled`, when given, is
    // called between batches of faces and may throw to stop the work. Throws SceneIndexError for a
    // vertex too far from the origin to be indexed.
    void add_mesh(const TriangleMesh& mesh, const std::function<void()>& check_cancelled = {});
    SceneIndex finish();

   private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
  };

  SceneIndex();
  ~SceneIndex();
  SceneIndex(SceneIndex&&) noexcept;
  SceneIndex& operator=(SceneIndex&&) noexcept;

  // Atomic, checked write (core/atomic_file.h); returns the file's stamp for the caller's
  // completion record. Both throw SceneIndexError naming the file and the cause.
  core::FileStamp save(const std::filesystem::path& path) const;
  static SceneIndex load(const std::filesystem::path& path);

  // Distance along the unit `direction` from `origin` to the entry of the first active voxel in
  // [t_near, t_far], or +inf. Thread-safe: each call uses its own accessor.
  float first_hit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_near,
                  float t_far) const;
  bool blocked(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_near, float t_far) const {
    return first_hit(origin, direction, t_near, t_far) < std::numeric_limits<float>::infinity();
  }

  double voxel_size() const;
  std::size_t active_voxels() const;
  std::size_t memory_bytes() const;  // resident size of the grid
  Box3 bounds() const;               // world box of the active voxels (empty for an empty index)
  bool empty() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace utx::scene
