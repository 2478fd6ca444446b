#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene/mesh.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

const char* kAsciiQuad =
    "ply\nformat ascii 1.0\ncomment two triangles and a quad\nelement vertex 5\nproperty float x\nproperty float y\n"
    "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 2\n"
    "property list uchar int vertex_indices\nend_header\n"
    "0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 255 255 255\n5 5 5 0 0 0\n"
    "3 0 1 2\n4 0 1 2 3\n";

std::string binary_ply(const std::vector<Eigen::Vector3f>& vertices, const std::vector<std::vector<std::int32_t>>& faces,
                       std::size_t declared_faces) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(declared_faces) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : vertices) s.append(reinterpret_cast<const char*>(v.data()), 12);
  for (const auto& f : faces) {
    s.push_back(static_cast<char>(f.size()));
    s.append(reinterpret_cast<const char*>(f.data()), 4 * f.size());
  }
  return s;
}

const std::vector<Eigen::Vector3f> kSquare = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

TEST(Mesh, VertexNormalSumsWeightFacesByArea) {
  TriangleMesh mesh;
  // A flat face of twice-area 1 and an upright one of twice-area 4 meeting at vertex 0.
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}, {2, 0, 0}};
  mesh.faces = {{0, 1, 2}, {0, 3, 4}};
  const std::vector<Eigen::Vector3d> sums = mesh.vertex_normal_sums();
  ASSERT_EQ(sums.size(), 5u);
  EXPECT_TRUE(sums[0].isApprox(Eigen::Vector3d(0, 4, 1))) << sums[0].transpose();
  EXPECT_TRUE(sums[1].isApprox(Eigen::Vector3d(0, 0, 1))) << sums[1].transpose();
  EXPECT_TRUE(sums[3].isApprox(Eigen::Vector3d(0, 4, 0))) << sums[3].transpose();
}

TEST(MeshLoad, AsciiPlyFansPolygonsAndLinearisesColours) {
  TempDir dir;
  MeshReport report;
  // The quad's first triangle (0 1 2) duplicates the triangle before it.
  const TriangleMesh mesh = load_mesh(dir.write("quad.ply", kAsciiQuad), &report);
  ASSERT_EQ(mesh.num_vertices(), 5u);
  ASSERT_EQ(mesh.num_faces(), 2u);
  EXPECT_EQ(report.duplicate_faces_removed, 1u);
  EXPECT_EQ(report.unreferenced_vertices, 1u);
  EXPECT_EQ(mesh.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(mesh.faces[1], (Face{0, 2, 3}));
  ASSERT_EQ(mesh.vertex_colors.size(), 5u);
  EXPECT_FLOAT_EQ(mesh.vertex_colors[0].x(), 1.0f);
  EXPECT_FLOAT_EQ(mesh.vertex_colors[0].y(), 0.0f);
  EXPECT_FLOAT_EQ(mesh.vertex_colors[3].z(), 1.0f);
  EXPECT_DOUBLE_EQ(mesh.face_area(1), 0.5);
  EXPECT_NEAR(mesh.face_normal(0).z(), 1.0, 1e-12);
}

TEST(MeshLoad, BinaryPlyRoundTripsThroughSavePly) {
  TempDir dir;
  TriangleMesh mesh;
  mesh.vertices = kSquare;
  mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  mesh.vertex_colors = {{0.0f, 0.5f, 1.0f}, {1, 1, 1}, {0, 0, 0}, {0.25f, 0.25f, 0.25f}};
  save_ply(mesh, dir / "out.ply");
  EXPECT_EQ(dir.count_files(), 1u);  // no temporary left
  const TriangleMesh back = load_mesh(dir / "out.ply");
  ASSERT_EQ(back.num_faces(), 2u);
  EXPECT_EQ(back.faces[1], (Face{0, 2, 3}));
  EXPECT_EQ(back.vertices[2], mesh.vertices[2]);
  // 8-bit sRGB storage: within one code value.
  EXPECT_NEAR(back.vertex_colors[0].y(), 0.5f, 0.005f);
  EXPECT_NEAR(back.vertex_colors[3].x(), 0.25f, 0.005f);
}

// At 4,000 km floats are 0.5 m apart: read in double and moved to a local origin, vertices a few
// millimetres apart stay apart, in ASCII and binary PLY (double properties) and OBJ alike.
TEST(MeshLoad, FarCoordinatesKeepMillimetresRelativeToAnOrigin) {
  TempDir dir;
  const Eigen::Vector3d origin(500000, 4000000, 100);
  dir.write("far.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                       "500000.0046 4000000.0046 100.0046\n500001.0037 4000000.0012 100\n500000.0011 4000001.0029 100.5\n3 0 1 2\n");
  dir.write("far.obj", "v 500000.0046 4000000.0046 100.0046\nv 500001.0037 4000000.0012 100\nv 500000.0011 4000001.0029 100.5\nf 1 2 3\n");
  for (const char* name : {"far.ply", "far.obj"}) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = load_mesh(dir / name, origin);
    EXPECT_NEAR(mesh.vertices[0].x(), 0.0046, 1e-6);
    EXPECT_NEAR(mesh.vertices[0].y(), 0.0046, 1e-6);
    EXPECT_NEAR(mesh.vertices[1].x(), 1.0037, 1e-6);
    EXPECT_NEAR(mesh.vertices[2].y(), 1.0029, 1e-6);
    EXPECT_NEAR(mesh.vertices[2].z(), 0.5, 1e-6);
  }
  // Written back with the origin: binary doubles in the user's frame, read again to the micrometre.
  const TriangleMesh local = load_mesh(dir / "far.ply", origin);
  save_ply(local, dir / "back.ply", origin);
  const TriangleMesh again = load_mesh(dir / "back.ply", origin);
  for (std::size_t v = 0; v < 3; ++v) EXPECT_EQ(again.vertices[v], local.vertices[v]);
  const TriangleMesh other_origin = load_mesh(dir / "back.ply", origin + Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR(other_origin.vertices[1].x(), 0.0037, 1e-6);
}

TEST(MeshLoad, ObjWithSlashesAndNegativeIndices) {
  TempDir dir;
  const auto path = dir.write("m.obj", "# test\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nv 0 1 0\nf 1/1 2/1 3/1\nf -4//1 -2//1 -1//1\n");
  const TriangleMesh mesh = load_mesh(path);
  ASSERT_EQ(mesh.num_faces(), 2u);
  EXPECT_EQ(mesh.faces[1], (Face{0, 2, 3}));
}

TEST(MeshLoad, DegenerateAndDuplicateFacesAreRemovedAndCounted) {
  TempDir dir;
  std::vector<Eigen::Vector3f> v = kSquare;
  v.push_back({2, 0, 0});  // collinear with 0 and 1
  const auto path = dir.write("d.ply", binary_ply(v, {{0, 1, 2}, {0, 0, 3}, {0, 1, 4}, {2, 1, 0}, {0, 2, 3}}, 5));
  MeshReport report;
  const TriangleMesh mesh = load_mesh(path, &report);
  EXPECT_EQ(report.degenerate_faces_removed, 2u);  // repeated vertex, zero area
  EXPECT_EQ(report.duplicate_faces_removed, 1u);   // {2,1,0} is {0,1,2} reversed
  ASSERT_EQ(mesh.num_faces(), 2u);
  EXPECT_EQ(mesh.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(mesh.faces[1], (Face{0, 2, 3}));
  EXPECT_THAT(report.warnings(), ::testing::Contains(HasSubstr("2 degenerate")));
}

TEST(MeshLoad, NonManifoldEdgesAreCountedAndTheirFacesKept) {
  TempDir dir;
  // Three triangles share the edge 0-1 (a "fin").
  const std::vector<Eigen::Vector3f> v = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1, 0}, {0.5f, 0, 1}};
  const auto path = dir.write("fin.ply", binary_ply(v, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}, 3));
  MeshReport report;
  const TriangleMesh mesh = load_mesh(path, &report);
  EXPECT_EQ(mesh.num_faces(), 3u);
  EXPECT_EQ(report.non_manifold_edges, 1u);
}

TEST(MeshErrors, NaNCoordinateNamesFileAndVertex) {
  TempDir dir;
  std::vector<Eigen::Vector3f> v = kSquare;
  v[2].y() = std::numeric_limits<float>::quiet_NaN();
  const auto path = dir.write("nan.ply", binary_ply(v, {{0, 1, 2}}, 1));
  try {
    load_mesh(path);
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), HasSubstr("nan.ply"));
    EXPECT_THAT(e.what(), HasSubstr("vertex 2"));
    EXPECT_THAT(e.what(), HasSubstr("NaN"));
  }
}

TEST(MeshErrors, IndexOutOfRangeNamesFace) {
  TempDir dir;
  const auto path = dir.write("idx.ply", binary_ply(kSquare, {{0, 1, 2}, {0, 2, 7}}, 2));
  try {
    load_mesh(path);
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), HasSubstr("idx.ply"));
    EXPECT_THAT(e.what(), HasSubstr("face 1"));
    EXPECT_THAT(e.what(), HasSubstr("index 7"));
  }
}

TEST(MeshErrors, TruncatedBinaryFile) {
  TempDir dir;
  const auto path = dir.write("cut.ply", binary_ply(kSquare, {{0, 1, 2}, {0, 2, 3}}, 3));  // declares 3 faces, has 2
  try {
    load_mesh(path);
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cut.ply"));
    EXPECT_THAT(e.what(), HasSubstr("face 2"));
    EXPECT_THAT(e.what(), HasSubstr("truncated"));
  }
}

TEST(MeshErrors, HeaderCountBeyondTheFileSizeIsAnErrorNotAnAllocation) {
  TempDir dir;
  // 4e9 vertices of 12 bytes would be 48 GB; the file has 4 bytes of body.
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  const auto path = dir.write("claims.ply", header + std::string(4, '\0'));
  const std::string size = std::to_string(std::filesystem::file_size(path));
  try {
    load_mesh(path);
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), HasSubstr("claims.ply"));
    EXPECT_THAT(e.what(), HasSubstr("4000000000 'vertex' elements of at least 12 byte(s) each"));
    EXPECT_THAT(e.what(), HasSubstr("the file is " + size + " bytes long (4 after the header)"));
  }
}

TEST(MeshErrors, AsciiFaceCountBeyondTheFileSizeIsAnError) {
  TempDir dir;
  std::string text = kAsciiQuad;
  text.replace(text.find("element face 2"), 14, "element face 3000000000");
  try {
    load_mesh(dir.write("faces.ply", text));
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), HasSubstr("faces.ply"));
    EXPECT_THAT(e.what(), HasSubstr("3000000000 'face' elements"));
  }
}

TEST(MeshErrors, ElementCountMustBeAnInteger) {
  TempDir dir;
  std::string text = kAsciiQuad;
  text.replace(text.find("element vertex 5"), 16, "element vertex 4e9");  // once read as 4
  try {
    load_mesh(dir.write("float_count.ply", text));
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), HasSubstr("float_count.ply"));
    EXPECT_THAT(e.what(), HasSubstr("header line 4: malformed element line 'element vertex 4e9'"));
  }
}

TEST(MeshErrors, AsciiLineWithMissingValueNamesTheLine) {
  TempDir dir;
  std::string text = kAsciiQuad;
  text.replace(text.find("1 1 0 0 0 255"), 13, "1 1 0 0 0");  // vertex 2, on line 16, lacks blue
  try {
    load_mesh(dir.write("short.ply", text));
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), HasSubstr("short.ply"));
    EXPECT_THAT(e.what(), HasSubstr("vertex 2 (line 16)"));
  }
}

TEST(MeshErrors, ObjBadIndexNamesTheLine) {
  TempDir dir;
  try {
    load_mesh(dir.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n"));
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.obj"));
    EXPECT_THAT(e.what(), HasSubstr("line 5"));
  }
}

TEST(MeshErrors, MissingFileAndEmptyMesh) {
  TempDir dir;
  EXPECT_THROW(load_mesh(dir / "absent.ply"), MeshError);
  EXPECT_THROW(load_mesh(dir.write("empty.ply", binary_ply(kSquare, {}, 0))), MeshError);
  EXPECT_THROW(load_mesh(dir.write("x.stl", "solid")), MeshError);
}

TEST(MeshSave, FailedWriteLeavesNothing) {
  TempDir dir;
  TriangleMesh mesh;
  mesh.vertices = kSquare;
  mesh.faces = {{0, 1, 2}};
  EXPECT_THROW(save_ply(mesh, dir / "no_such_folder" / "m.ply"), MeshError);
  EXPECT_EQ(dir.count_files(), 0u);
}

}  // namespace
}  // namespace utx::scene
