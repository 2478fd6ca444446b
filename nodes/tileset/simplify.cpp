#include "nodes/tileset/simplify.h"

#include <algorithm>
#include <array>
#include <map>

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
  // Simplified around the primitive's centre: float positions far from the origin lose digits.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
  for (const auto& v : p.positions) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3f centre = 0.5f * (lo + hi);
  std::vector<Eigen::Vector3f> local(p.positions.size());
  for (std::size_t i = 0; i < local.size(); ++i) local[i] = p.positions[i] - centre;
  const float* xyz = local.data()->data();
  const std::size_t target = std::max<std::size_t>(3, static_cast<std::size_t>(static_cast<double>(p.faces()) * keep) * 3);
  std::vector<std::uint32_t> indices(p.indices.size());
  float relative_error = 0;
  // target_error 1 (the whole extent): the face count alone decides where to stop.
  const std::size_t count =
      meshopt_simplify(indices.data(), p.indices.data(), p.indices.size(), xyz, local.size(), sizeof(Eigen::Vector3f),
                       target, 1.0f, meshopt_SimplifyLockBorder, &relative_error);
  indices.resize(count);
  const double scale = meshopt_simplifyScale(xyz, local.size(), sizeof(Eigen::Vector3f));

  Simplified out;
  out.error = static_cast<double>(relative_error) * scale;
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

std::vector<Eigen::Vector3f> border_positions(const LodPrimitive& p) {
  // Weld by exact position, then count the faces on each undirected edge.
  std::map<std::array<float, 3>, std::uint32_t> id_of;
  std::vector<std::uint32_t> welded(p.positions.size());
  std::vector<Eigen::Vector3f> position_of;
  for (std::size_t i = 0; i < p.positions.size(); ++i) {
    const std::array<float, 3> key{p.positions[i].x(), p.positions[i].y(), p.positions[i].z()};
    auto [it, fresh] = id_of.emplace(key, static_cast<std::uint32_t>(position_of.size()));
    if (fresh) position_of.push_back(p.positions[i]);
    welded[i] = it->second;
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (std::size_t f = 0; f + 2 < p.indices.size(); f += 3)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = welded[p.indices[f + k]], b = welded[p.indices[f + (k + 1) % 3]];
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  std::vector<char> on_border(position_of.size(), 0);
  for (const auto& [edge, n] : uses)
    if (n == 1) on_border[edge.first] = on_border[edge.second] = 1;
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < position_of.size(); ++i)
    if (on_border[i]) out.push_back(position_of[i]);
  return out;
}

}  // namespace utx::nodes::tileset
