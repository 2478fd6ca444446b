// The only translation unit that includes OpenVDB: its headers cost more compile time and memory than
// any other file of the build (docs/results.md, Build).

#include "scene/index/scene_index.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <fstream>
#include <system_error>

#include <Eigen/Geometry>
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tree/ValueAccessor.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "core/atomic_file.h"

namespace utx::scene {
namespace {

using openvdb::Coord;
using MaskTree = openvdb::MaskTree;
using MaskGrid = openvdb::MaskGrid;
using Internal1 = MaskTree::RootNodeType::ChildNodeType;  // 4096 voxels a side
using Internal2 = Internal1::ChildNodeType;                 // 128 voxels a side
using Leaf = MaskTree::LeafNodeType;                        // 8 voxels a side
using ConstAccessor = openvdb::tree::ValueAccessor<const MaskTree, /*IsSafe=*/false>;

constexpr const char* kGridName = "occupancy";

void initialise_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5), squared distance.
double squared_distance_to_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).squaredNorm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).squaredNorm();
}

// Index space: voxel (i, j, k) covers [i, i+1) x [j, j+1) x [k, k+1) in units of the voxel size.
// A voxel is marked when its centre lies within half a diagonal of the triangle: every voxel the
// triangle touches is marked (conservative), plus a thin shell around it.
void voxelise_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       openvdb::tree::ValueAccessor<MaskTree>& acc) {
  constexpr double kHalfDiagonalSq = 0.75;
  const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double n_len = n.norm();
  const Eigen::Vector3d unit_n = n_len > 0 ? Eigen::Vector3d(n / n_len) : Eigen::Vector3d::Zero();
  for (int k = static_cast<int>(std::floor(lo.z())); k <= static_cast<int>(std::floor(hi.z())); ++k)
    for (int j = static_cast<int>(std::floor(lo.y())); j <= static_cast<int>(std::floor(hi.y())); ++j)
      for (int i = static_cast<int>(std::floor(lo.x())); i <= static_cast<int>(std::floor(hi.x())); ++i) {
        const Eigen::Vector3d centre(i + 0.5, j + 0.5, k + 0.5);
        const double plane = unit_n.dot(centre - a);
        if (plane * plane > kHalfDiagonalSq) continue;
        if (squared_distance_to_triangle(centre, a, b, c) <= kHalfDiagonalSq) acc.setValueOn(Coord(i, j, k));
      }
}

// Amanatides–Woo traversal of cells 2^level voxels wide along p(t) = o + t d for t in [t0, t1].
// visit(cell origin in voxels, t_enter, t_exit) returns true to stop; march returns that.
template <class Visit>
bool march(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t0, double t1, int level, Visit&& visit) {
  const double cell = static_cast<double>(1 << level);
  const Eigen::Vector3d p = o + t0 * d;
  std::array<int, 3> c{}, step{};
  std::array<double, 3> t_max{}, t_delta{};
  for (int a = 0; a < 3; ++a) {
    c[a] = static_cast<int>(std::floor(p[a] / cell));
    if (d[a] > 0) {
      step[a] = 1;
      t_max[a] = t0 + ((c[a] + 1) * cell - p[a]) / d[a];
      t_delta[a] = cell / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      t_max[a] = t0 + (c[a] * cell - p[a]) / d[a];
      t_delta[a] = -cell / d[a];
    } else {
      t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  double t = t0;
  for (;;) {
    const int axis = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    const double t_exit = std::min(t_max[axis], t1);
    if (visit(Coord(c[0] << level, c[1] << level, c[2] << level), t, t_exit)) return true;
    if (t_max[axis] >= t1) return false;
    t = t_max[axis];
    c[axis] += step[axis];
    t_max[axis] += t_delta[axis];
  }
}

}  // namespace

struct SceneIndex::Impl {
  MaskGrid::Ptr grid;
  double voxel_size = 1;
  Box3 bounds;  // world box of the active voxels
  std::size_t active = 0;

  void finalise() {
    active = grid->activeVoxelCount();
    bounds = Box3{};
    if (active == 0) return;
    const openvdb::CoordBBox bb = grid->evalActiveVoxelBoundingBox();
    bounds.extend(Eigen::Vector3d(bb.min().x(), bb.min().y(), bb.min().z()) * voxel_size);
    bounds.extend(Eigen::Vector3d(bb.max().x() + 1, bb.max().y() + 1, bb.max().z() + 1) * voxel_size);
  }
};

struct SceneIndex::Builder::Impl {
  double voxel_size;
  MaskTree::Ptr tree = std::make_shared<MaskTree>();
};

SceneIndex::Builder::Builder(double voxel_size) : impl_(std::make_unique<Impl>()) {
  if (!(voxel_size > 0) || !std::isfinite(voxel_size))
    throw std::invalid_argument("SceneIndex: voxel size must be positive, got " + std::to_string(voxel_size));
  impl_->voxel_size = voxel_size;
  initialise_openvdb();
}
SceneIndex::Builder::~Builder() = default;

void SceneIndex::Builder::add_mesh(const TriangleMesh& mesh) {
  const double inv = 1.0 / impl_->voxel_size;
  auto voxelise_range = [&](const tbb::blocked_range<std::size_t>& range, MaskTree::Ptr tree) {
    if (!tree) tree = std::make_shared<MaskTree>();
    openvdb::tree::ValueAccessor<MaskTree> acc(*tree);
    for (std::size_t f = range.begin(); f != range.end(); ++f) {
      const Face& face = mesh.faces[f];
      voxelise_triangle(mesh.vertices[face[0]].cast<double>() * inv, mesh.vertices[face[1]].cast<double>() * inv,
                        mesh.vertices[face[2]].cast<double>() * inv, acc);
    }
    return tree;
  };
  auto merge = [](MaskTree::Ptr a, MaskTree::Ptr b) {
    if (!a) return b;
    if (!b) return a;
    a->topologyUnion(*b);
    return a;
  };
  MaskTree::Ptr part = tbb::parallel_reduce(tbb::blocked_range<std::size_t>(0, mesh.faces.size(), 2048),
                                            MaskTree::Ptr(), voxelise_range, merge);
  if (part) impl_->tree->topologyUnion(*part);
}

SceneIndex SceneIndex::Builder::finish() {
  SceneIndex index;
  index.impl_->voxel_size = impl_->voxel_size;
  index.impl_->grid = MaskGrid::create(impl_->tree);
  // Voxel (i, j, k) covers [i, i+1) * voxel_size: OpenVDB puts voxel centres on integer index
  // coordinates, hence the half-voxel shift, so that other tools see the voxels where they are.
  auto transform = openvdb::math::Transform::createLinearTransform(impl_->voxel_size);
  transform->postTranslate(openvdb::Vec3d(0.5 * impl_->voxel_size));
  index.impl_->grid->setTransform(transform);
  index.impl_->grid->setName(kGridName);
  index.impl_->finalise();
  impl_->tree = std::make_shared<MaskTree>();
  return index;
}

SceneIndex::SceneIndex() : impl_(std::make_unique<Impl>()) {
  initialise_openvdb();
  impl_->grid = MaskGrid::create();
}
SceneIndex::~SceneIndex() = default;
SceneIndex::SceneIndex(SceneIndex&&) noexcept = default;
SceneIndex& SceneIndex::operator=(SceneIndex&&) noexcept = default;

core::FileStamp SceneIndex::save(const std::filesystem::path& path) const {
  try {
    // Through a checked stream (openvdb::io::File writes with an unchecked std::ofstream, so a
    // short write went unnoticed and a truncated index was renamed into place).
    return core::write_file_atomically_stamped(path, [&](std::ostream& out) {
      openvdb::io::Stream(out).write(openvdb::GridCPtrVec{impl_->grid});
    });
  } catch (const openvdb::Exception& e) {
    throw SceneIndexError(path.string() + ": cannot write the scene index: " + e.what());
  } catch (const core::FileWriteError& e) {
    throw SceneIndexError(std::string(e.what()) + " (scene index)");
  }
}

SceneIndex SceneIndex::load(const std::filesystem::path& path) {
  initialise_openvdb();
  SceneIndex index;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneIndexError(path.string() + ": cannot open the scene index");
  try {
    openvdb::io::Stream stream(in, /*delayLoad=*/false);
    openvdb::GridBase::Ptr found;
    for (const auto& g : *stream.getGrids())
      if (g && g->getName() == kGridName) found = g;
    if (!found) throw SceneIndexError(path.string() + ": no grid named '" + kGridName + "'");
    auto grid = openvdb::gridPtrCast<MaskGrid>(found);
    if (!grid) throw SceneIndexError(path.string() + ": grid '" + kGridName + "' is not a mask grid");
    const openvdb::Vec3d vs = grid->voxelSize();
    if (!(vs[0] > 0) || vs[0] != vs[1] || vs[0] != vs[2])
      throw SceneIndexError(path.string() + ": grid '" + kGridName + "' does not have cubic voxels");
    index.impl_->grid = grid;
    index.impl_->voxel_size = vs[0];
  } catch (const SceneIndexError&) {
    throw;
  } catch (const std::exception& e) {  // openvdb::Exception, and std::bad_alloc for damaged sizes
    throw SceneIndexError(path.string() + ": cannot read the scene index: " + e.what());
  }
  index.impl_->finalise();
  return index;
}

float SceneIndex::first_hit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_near,
                            float t_far) const {
  constexpr float kNone = std::numeric_limits<float>::infinity();
  if (impl_->active == 0 || !(t_far > t_near)) return kNone;
  const double inv = 1.0 / impl_->voxel_size;
  const Eigen::Vector3d o = origin.cast<double>() * inv, d = direction.cast<double>() * inv;
  // Clip to the active box (slab test) so rays towards far cameras cost nothing outside the scene.
  double t0 = t_near, t1 = t_far;
  for (int a = 0; a < 3; ++a) {
    const double lo = impl_->bounds.min[a] * inv, hi = impl_->bounds.max[a] * inv;
    if (d[a] == 0) {
      if (o[a] < lo || o[a] >= hi) return kNone;
      continue;
    }
    double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t1 > t0)) return kNone;

  ConstAccessor acc(impl_->grid->constTree());
  double hit = kNone;
  // Three levels of the tree: skip empty 128^3 nodes, then empty 8^3 leaves, then test voxels.
  march(o, d, t0, t1, 7, [&](const Coord& c2, double a2, double b2) {
    if (acc.probeConstNode<Internal2>(c2) == nullptr && !acc.isValueOn(c2)) return false;
    return march(o, d, a2, b2, 3, [&](const Coord& c3, double a3, double b3) {
      if (acc.probeConstLeaf(c3) == nullptr && !acc.isValueOn(c3)) return false;
      return march(o, d, a3, b3, 0, [&](const Coord& v, double a0, double) {
        if (!acc.isValueOn(v)) return false;
        hit = a0;
        return true;
      });
    });
  });
  return static_cast<float>(hit);
}

double SceneIndex::voxel_size() const { return impl_->voxel_size; }
std::size_t SceneIndex::active_voxels() const { return impl_->active; }
std::size_t SceneIndex::memory_bytes() const { return impl_->grid->memUsage(); }
Box3 SceneIndex::bounds() const { return impl_->bounds; }
bool SceneIndex::empty() const { return impl_->active == 0; }

}  // namespace utx::scene
