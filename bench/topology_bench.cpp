// Mesh topology on one thread: the project's edge-use arrays (nodes/common/edge_uses.h, which
// texture patches, patch seams, charts and the unseen fill are built from) against OpenMesh's
// half-edge structure built from the same loaded arrays, for the job both serve most: texture
// patches (connected faces of one photo) and their boundary vertices, as VertexAdjust builds them.
// Counters say what each found, and how many faces OpenMesh refused (a face on an edge that
// already has two faces, or one that would make a vertex non-manifold, is not added).
// Results: docs/results.md ("Mesh topology: own edge arrays or OpenMesh").
//
//   utexgen_topology_bench [--mesh FILE.ply]... [benchmark flags]
//
// Without --mesh: the repository's real drone mesh, data/brighton_beach_1000/mesh_odm_laz_25cm_enu.ply.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "nodes/common/edge_uses.h"
#include "nodes/common/labeling.h"
#include "nodes/vertex_adjust/patch_builder.h"
#include "scene/mesh.h"

namespace {

namespace fs = std::filesystem;
using HalfEdgeMesh = OpenMesh::TriMesh_ArrayKernelT<>;

struct Input {
  std::string name;
  utx::scene::TriangleMesh mesh;
  utx::nodes::Labeling labeling;
  utx::scene::MeshReport report;
};
std::vector<Input> g_inputs;

// A labeling with patches of the size photos give a drone mesh: faces of one facing (up or one of
// four sides) inside a 12 m cell share a view, hashed over 24 views so that neighbouring cells
// mostly differ.
utx::nodes::Labeling cell_labeling(const utx::scene::TriangleMesh& mesh) {
  utx::nodes::Labeling labeling;
  labeling.face_view.resize(mesh.num_faces());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d c = mesh.face_centroid(f), n = mesh.face_normal(f);
    const int facing = std::abs(n.z()) > 0.7              ? 0
                       : std::abs(n.x()) > std::abs(n.y()) ? (n.x() > 0 ? 1 : 2)
                                                           : (n.y() > 0 ? 3 : 4);
    const auto cx = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(c.x() / 12.0)) & 0xffff);
    const auto cy = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(c.y() / 12.0)) & 0xffff);
    const std::uint32_t cell = (cx * 73856093u) ^ (cy * 19349663u) ^ (static_cast<std::uint32_t>(facing) * 83492791u);
    labeling.face_view[f] = static_cast<std::int32_t>((cell * 2654435761u >> 8) % 24u);
  }
  return labeling;
}

struct HalfEdgeBuild {
  HalfEdgeMesh mesh;
  std::vector<HalfEdgeMesh::FaceHandle> face_of;  // per input face; invalid where refused
  std::size_t refused = 0;
};

HalfEdgeBuild build_half_edges(const utx::scene::TriangleMesh& mesh) {
  HalfEdgeBuild b;
  b.mesh.reserve(mesh.num_vertices(), mesh.num_faces() * 3 / 2, mesh.num_faces());
  std::vector<HalfEdgeMesh::VertexHandle> vertex(mesh.num_vertices());
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3f& p = mesh.vertices[v];
    vertex[v] = b.mesh.add_vertex(HalfEdgeMesh::Point(p.x(), p.y(), p.z()));
  }
  b.face_of.resize(mesh.num_faces());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto& t = mesh.faces[f];
    b.face_of[f] = b.mesh.add_face(vertex[t[0]], vertex[t[1]], vertex[t[2]]);
    b.refused += !b.face_of[f].is_valid();
  }
  return b;
}

struct PatchCounts {
  std::size_t patches = 0;
  std::size_t boundary_vertices = 0;  // summed over patches
};

// Texture patches over OpenMesh's face-face adjacency; a patch vertex is a boundary vertex where
// the mesh has a border or a face around it lies in another patch (the rules of patch_builder).
PatchCounts half_edge_patches(const HalfEdgeBuild& b, const utx::nodes::Labeling& labeling) {
  const HalfEdgeMesh& m = b.mesh;
  const auto at = [](HalfEdgeMesh::FaceHandle f) { return static_cast<std::size_t>(f.idx()); };
  std::vector<std::int32_t> view_of(m.n_faces(), utx::nodes::kNoView);
  for (std::size_t f = 0; f < b.face_of.size(); ++f)
    if (b.face_of[f].is_valid()) view_of[at(b.face_of[f])] = labeling.face_view[f];
  constexpr std::uint32_t kNone = UINT32_MAX;
  std::vector<std::uint32_t> patch_of(m.n_faces(), kNone);
  std::vector<HalfEdgeMesh::FaceHandle> stack;
  PatchCounts counts;
  for (const auto seed : m.faces()) {
    if (patch_of[at(seed)] != kNone) continue;
    const auto patch = static_cast<std::uint32_t>(counts.patches++);
    patch_of[at(seed)] = patch;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const auto f = stack.back();
      stack.pop_back();
      for (const auto g : m.ff_range(f))
        if (patch_of[at(g)] == kNone && view_of[at(g)] == view_of[at(f)]) {
          patch_of[at(g)] = patch;
          stack.push_back(g);
        }
    }
  }
  std::vector<std::uint32_t> around;
  for (const auto v : m.vertices()) {
    around.clear();
    for (const auto f : m.vf_range(v)) around.push_back(patch_of[at(f)]);
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    if (around.size() > 1 || m.is_boundary(v)) counts.boundary_vertices += around.size();
  }
  return counts;
}

PatchCounts own_patches(const utx::scene::TriangleMesh& mesh, const utx::nodes::Labeling& labeling) {
  const utx::nodes::TexturePatches patches = utx::nodes::build_texture_patches(mesh, labeling, 24);
  PatchCounts counts;
  counts.patches = patches.patches.size();
  for (const auto& p : patches.patches)
    counts.boundary_vertices += static_cast<std::size_t>(std::accumulate(p.boundary.begin(), p.boundary.end(), 0));
  return counts;
}

void BM_OwnEdgeUses(benchmark::State& state, const Input* in) {
  for (auto _ : state) benchmark::DoNotOptimize(utx::nodes::sorted_edge_uses(in->mesh));
  state.counters["faces"] = static_cast<double>(in->mesh.num_faces());
}

void BM_OpenMeshBuild(benchmark::State& state, const Input* in) {
  std::size_t refused = 0;
  for (auto _ : state) {
    HalfEdgeBuild b = build_half_edges(in->mesh);
    refused = b.refused;
    benchmark::DoNotOptimize(b.mesh.n_halfedges());
  }
  state.counters["faces"] = static_cast<double>(in->mesh.num_faces());
  state.counters["non_manifold_edges"] = static_cast<double>(in->report.non_manifold_edges);
  state.counters["refused_faces"] = static_cast<double>(refused);
}

void BM_OwnPatches(benchmark::State& state, const Input* in) {
  PatchCounts counts;
  for (auto _ : state) counts = own_patches(in->mesh, in->labeling);
  state.counters["patches"] = static_cast<double>(counts.patches);
  state.counters["boundary_vertices"] = static_cast<double>(counts.boundary_vertices);
}

// The half-edge structure is built inside the loop: a tile's patches are made once per tile, from
// the loaded arrays, so building it is part of the job.
void BM_OpenMeshPatches(benchmark::State& state, const Input* in) {
  PatchCounts counts;
  std::size_t refused = 0;
  for (auto _ : state) {
    const HalfEdgeBuild b = build_half_edges(in->mesh);
    refused = b.refused;
    counts = half_edge_patches(b, in->labeling);
  }
  state.counters["patches"] = static_cast<double>(counts.patches);
  state.counters["boundary_vertices"] = static_cast<double>(counts.boundary_vertices);
  state.counters["refused_faces"] = static_cast<double>(refused);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> meshes;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--mesh" && i + 1 < argc) meshes.emplace_back(argv[++i]);
    else rest.push_back(argv[i]);
  }
  if (meshes.empty())
    meshes.push_back(fs::path(UTEXGEN_SOURCE_DIR) / "data" / "brighton_beach_1000" / "mesh_odm_laz_25cm_enu.ply");
  omerr().disable();  // one line per refused face otherwise; they are counted instead
  try {
    for (const fs::path& file : meshes) {
      Input in;
      in.name = file.filename().string();
      in.mesh = utx::scene::load_mesh(file, &in.report);
      in.labeling = cell_labeling(in.mesh);
      g_inputs.push_back(std::move(in));
    }
  } catch (const std::exception& e) {
    std::cerr << "utexgen_topology_bench: " << e.what() << "\n";
    return 2;
  }
  using Bench = void (*)(benchmark::State&, const Input*);
  const std::pair<std::string, Bench> benches[] = {{"own_edge_uses", BM_OwnEdgeUses},
                                                   {"openmesh_build", BM_OpenMeshBuild},
                                                   {"own_patches", BM_OwnPatches},
                                                   {"openmesh_patches", BM_OpenMeshPatches}};
  for (const Input& in : g_inputs)
    for (const auto& [name, bench] : benches)
      benchmark::RegisterBenchmark((name + "/" + in.name).c_str(), bench, &in)->Unit(benchmark::kMillisecond);
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  if (benchmark::ReportUnrecognizedArguments(count, rest.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
