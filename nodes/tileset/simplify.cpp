#include "nodes/tileset/simplify.h"

#include <algorithm>
#include <cmath>

#include <meshoptimizer.h>
#include <tbb/parallel_for.h>

namespace utx::nodes::tileset {
namespace {

// Primitives this small are kept whole: a simplifier gains nothing on them.
constexpr std::size_t kMinFacesToSimplify = 16;

struct Simplified {
  LodPrimitive primitive;
  double error = 0;
};

Simplified simplify_primitive(const LodPrimitive& p, double keep) {
  if (p.faces() < kMinFacesToSimplify) return {p, 0.0};
  SimplifiedTriangles kept = simplify_triangles(p.positions, p.indices, keep);
  std::vector<std::uint32_t>& indices = kept.indices;
  Simplified out;
  out.error = kept.error;
  LodPrimitive& q = out.primitive;
  q.tile = p.tile;
  q.page = p.page;
  std::vector<std::uint32_t> remap(p.positions.size(), UINT32_MAX);
  for (auto& i : indices) {
    if (remap[i] == UINT32_MAX) {
      remap[i] = static_cast<std::uint32_t>(q.positions.size());
      q.positions.push_back(p.positions[i]);
      q.normals.push_back(p.normals[i]);
      q.views.push_back(p.views[i]);
      if (!p.texcoords.empty()) q.texcoords.push_back(p.texcoords[i]);
    }
    i = remap[i];
  }
  q.indices = std::move(indices);
  return out;
}

}  // namespace

SimplifiedTriangles simplify_triangles(const std::vector<Eigen::Vector3f>& positions,
                                       const std::vector<std::uint32_t>& indices, double keep) {
  const std::size_t faces = indices.size() / 3;
  if (faces < kMinFacesToSimplify) return {indices, 0.0};
  // Simplified around the surface's centre: float positions far from the origin lose digits.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
  for (const auto& v : positions) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3f centre = 0.5f * (lo + hi);
  std::vector<Eigen::Vector3f> local(positions.size());
  for (std::size_t i = 0; i < local.size(); ++i) local[i] = positions[i] - centre;
  const float* xyz = local.data()->data();
  const std::size_t target = std::max<std::size_t>(3, static_cast<std::size_t>(static_cast<double>(faces) * keep) * 3);
  SimplifiedTriangles out;
  out.indices.resize(indices.size());
  float relative_error = 0;
  // target_error 1 (the whole extent): the face count alone decides where to stop.
  const std::size_t count = meshopt_simplify(out.indices.data(), indices.data(), indices.size(), xyz, local.size(),
                                             sizeof(Eigen::Vector3f), target, 1.0f, meshopt_SimplifyLockBorder, &relative_error);
  out.indices.resize(count);
  out.error = static_cast<double>(relative_error) * meshopt_simplifyScale(xyz, local.size(), sizeof(Eigen::Vector3f));
  return out;
}

SimplifyResult simplify_level(const LodMesh& mesh, double keep) {
  std::vector<Simplified> parts(mesh.primitives.size());
  tbb::parallel_for(std::size_t{0}, parts.size(), [&](std::size_t i) { parts[i] = simplify_primitive(mesh.primitives[i], keep); });
  SimplifyResult result;
  result.mesh.pages = mesh.pages;
  result.mesh.translation = mesh.translation;
  for (auto& part : parts) {
    result.error = std::max(result.error, part.error);
    if (!part.primitive.indices.empty()) result.mesh.primitives.push_back(std::move(part.primitive));
  }
  return result;
}

}  // namespace utx::nodes::tileset
