// The only translation unit that includes OpenVDB: its headers cost more compile time and memory than
// any other file of the build (docs/results.md, Build).

#include "scene/index/scene_index.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <fstream>
#include <functional>
#include <limits>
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

// The range [lo, hi] of v over the points of triangle (u, v) coordinates p[0..2] whose u lies in
// [u0, u1]; false when there is none. The triangle is convex, so the extremes are among its
// vertices in the strip and its edges' crossings of the strip's two sides.
bool v_range_in_strip(const std::array<Eigen::Vector2d, 3>& p, double u0, double u1, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  auto take = [&](double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (int e = 0; e < 3; ++e) {
    const Eigen::Vector2d& a = p[e];
    const Eigen::Vector2d& b = p[(e + 1) % 3];
    if (a.x() >= u0 && a.x() <= u1) take(a.y());
    for (const double side : {u0, u1})
      if ((a.x() - side) * (b.x() - side) < 0) take(a.y() + (b.y() - a.y()) * (side - a.x()) / (b.x() - a.x()));
  }
  return lo <= hi;
}

// Index space: voxel (i, j, k) covers [i, i+1) x [j, j+1) x [k, k+1) in units of the voxel size.
// Of the voxels the triangle's bounding box overlaps, one is marked when its centre lies within
// half a diagonal of the triangle: every voxel the triangle touches is marked (conservative), plus
// a thin shell around it.
//
// The candidates are visited column by column along the axis the triangle faces most, only where
// the column's centre is within half a diagonal of the triangle's projection, and within a column
// only near the triangle's plane: the work grows with the triangle's area, not with the volume of
// its bounding box (a sliver to a stray vertex would otherwise cost the cube of its length). A
// degenerate triangle has no plane; its columns run along the bounding box's thinnest axis.
void voxelise_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       openvdb::tree::ValueAccessor<MaskTree>& acc) {
  constexpr double kHalfDiagonalSq = 0.75;
  const double half_diagonal = std::sqrt(kHalfDiagonalSq);
  const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
  const Eigen::Vector3i first = lo.array().floor().cast<int>(), last = hi.array().floor().cast<int>();
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double n_len = n.norm();
  const bool has_plane = n_len > 0;
  const Eigen::Vector3d unit_n = has_plane ? Eigen::Vector3d(n / n_len) : Eigen::Vector3d::Zero();
  // Most triangles of a mesh span a few voxels: testing each of their box's voxels costs less than
  // setting up the columns.
  constexpr std::int64_t kSmallBox = 64;
  const Eigen::Array<std::int64_t, 3, 1> extent = (last - first).array().cast<std::int64_t>() + 1;
  if (extent.prod() <= kSmallBox) {
    for (int k = first.z(); k <= last.z(); ++k)
      for (int j = first.y(); j <= last.y(); ++j)
        for (int i = first.x(); i <= last.x(); ++i) {
          const Eigen::Vector3d centre(i + 0.5, j + 0.5, k + 0.5);
          const double plane = unit_n.dot(centre - a);
          if (plane * plane > kHalfDiagonalSq) continue;
          if (squared_distance_to_triangle(centre, a, b, c) <= kHalfDiagonalSq) acc.setValueOn(Coord(i, j, k));
        }
    return;
  }
  int w = 0;
  if (has_plane) {
    unit_n.cwiseAbs().maxCoeff(&w);
  } else {
    (hi - lo).minCoeff(&w);
  }
  const int u = (w + 1) % 3, v = (w + 2) % 3;
  const std::array<Eigen::Vector2d, 3> projected = {Eigen::Vector2d(a[u], a[v]), Eigen::Vector2d(b[u], b[v]),
                                                    Eigen::Vector2d(c[u], c[v])};
  Eigen::Vector3i voxel;
  Eigen::Vector3d centre;
  for (voxel[u] = first[u]; voxel[u] <= last[u]; ++voxel[u]) {
    centre[u] = voxel[u] + 0.5;
    // A centre within half a diagonal of the triangle projects within half a diagonal of its
    // projection.
    double v_lo = 0, v_hi = 0;
    if (!v_range_in_strip(projected, centre[u] - half_diagonal, centre[u] + half_diagonal, v_lo, v_hi)) continue;
    const int j_first = std::max(first[v], static_cast<int>(std::floor(v_lo - half_diagonal - 0.5)));
    const int j_last = std::min(last[v], static_cast<int>(std::ceil(v_hi + half_diagonal - 0.5)));
    for (voxel[v] = j_first; voxel[v] <= j_last; ++voxel[v]) {
      centre[v] = voxel[v] + 0.5;
      int k_first = first[w], k_last = last[w];
      if (has_plane) {
        // |unit_n . (centre - a)| <= half_diagonal, solved for the centre's w coordinate.
        const double rest = unit_n[u] * (centre[u] - a[u]) + unit_n[v] * (centre[v] - a[v]);
        const double w1 = a[w] + (-half_diagonal - rest) / unit_n[w], w2 = a[w] + (half_diagonal - rest) / unit_n[w];
        k_first = std::max(k_first, static_cast<int>(std::floor(std::min(w1, w2) - 0.5)));
        k_last = std::min(k_last, static_cast<int>(std::ceil(std::max(w1, w2) - 0.5)));
      }
      for (voxel[w] = k_first; voxel[w] <= k_last; ++voxel[w]) {
        centre[w] = voxel[w] + 0.5;
        if (squared_distance_to_triangle(centre, a, b, c) <= kHalfDiagonalSq)
          acc.setValueOn(Coord(voxel[0], voxel[1], voxel[2]));
      }
    }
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

void SceneIndex::Builder::add_mesh(const TriangleMesh& mesh, const std::function<void()>& check_cancelled) {
  const double inv = 1.0 / impl_->voxel_size;
  // Voxel coordinates are ints: a vertex beyond their range cannot be indexed (and would be
  // undefined behaviour to convert).
  constexpr double kLimit = double(1 << 30);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!((mesh.vertices[i].cast<double>() * inv).cwiseAbs().maxCoeff() < kLimit))
      throw SceneIndexError("vertex " + std::to_string(i) + " lies " + std::to_string(mesh.vertices[i].norm()) +
                            " from the scene origin, beyond what an index of voxel size " +
                            std::to_string(impl_->voxel_size) + " can hold");
  auto voxelise_range = [&](const tbb::blocked_range<std::size_t>& range, MaskTree::Ptr tree) {
    if (check_cancelled) check_cancelled();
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
