// Mesh files that are not what they claim: not a regular file, a binary PLY far larger than its
// header declares, data after the declared elements, a header that never ends, a text file whose
// end is binary. Each is refused naming the file, before the body is read where the header or the
// file's end already tells. The gigabyte files are sparse: they cost no disk.
#include <filesystem>
#include <string>

#include <sys/stat.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene/mesh.h"
#include "scene/mesh_readers.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::TempDir;

const std::string kAsciiTriangle =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

TriangleMesh triangle() {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.faces = {{0, 1, 2}};
  return mesh;
}

// The message load_mesh throws for `path`, or "" when it loads.
std::string load_error(const fs::path& path) {
  try {
    (void)load_mesh(path);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

std::string parse_error(const std::string& bytes) {
  try {
    (void)parse_ply(bytes, "m.ply");
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshInput, AMeshThatIsNotARegularFileIsRefusedBeforeItIsOpened) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo.ply").c_str(), 0600), 0);  // opened for reading, it would block for ever
  EXPECT_THAT(load_error(dir / "fifo.ply"), HasSubstr("mesh '" + (dir / "fifo.ply").string() + "': is a FIFO (named pipe)"));
  fs::create_symlink("/dev/zero", dir / "zero.obj");
  EXPECT_THAT(load_error(dir / "zero.obj"), HasSubstr("zero.obj': is a character device, not a regular file"));
  fs::create_directories(dir / "folder.ply");
  EXPECT_THAT(load_error(dir / "folder.ply"), HasSubstr("folder.ply': is a folder, not a file"));
  fs::create_symlink(dir / "loop.ply", dir / "loop.ply");
  EXPECT_THAT(load_error(dir / "loop.ply"), HasSubstr("loop.ply': is a symbolic link that loops"));
  EXPECT_THAT(load_error(dir / "absent.ply"), HasSubstr("absent.ply': does not exist"));
}

TEST(MeshInput, BinaryPlyFarLargerThanItsHeaderDeclaresIsRefusedBeforeItIsRead) {
  TempDir dir;
  save_ply(triangle(), dir / "padded.ply");
  const std::uintmax_t valid = fs::file_size(dir / "padded.ply");
  const std::uintmax_t size = std::uintmax_t{2} << 30;  // a valid mesh followed by 2 GiB of zeros
  fs::resize_file(dir / "padded.ply", size);
  const std::string e = load_error(dir / "padded.ply");
  EXPECT_THAT(e, HasSubstr("padded.ply': the file is " + std::to_string(size) + " bytes, but the elements its header "
                           "declares take at most "));
  EXPECT_THAT(e, HasSubstr("bytes are not described by the header"));
  // Within the bound the header allows (a face list may hold up to 255 indices), the bytes after
  // the last element are counted once the elements are read.
  fs::resize_file(dir / "padded.ply", valid + 200);
  EXPECT_THAT(load_error(dir / "padded.ply"),
              HasSubstr("padded.ply': 200 bytes follow the last element the header declares (at most 64 may)"));
  // A trailing newline, as some writers add, is no reason to refuse a mesh.
  fs::resize_file(dir / "padded.ply", valid + 1);
  EXPECT_EQ(load_error(dir / "padded.ply"), "");
}

TEST(MeshInput, AsciiPlyWithDataAfterTheDeclaredElementsIsRefused) {
  EXPECT_EQ(parse_error(kAsciiTriangle + "\n\n  \r\n"), "");  // white space after the last element is fine
  // A second face: the header's counts say less than the file holds, and the face would be lost.
  EXPECT_THAT(parse_error(kAsciiTriangle + "\n3 0 2 1\n"),
              HasSubstr("mesh 'm.ply': line 15: data after the last element the header declares"));
}

TEST(MeshInput, AsciiPlyFollowedByZerosIsRefusedBeforeItIsRead) {
  TempDir dir;
  const fs::path path = dir.write("zeros.ply", kAsciiTriangle);
  const std::uintmax_t size = std::uintmax_t{2} << 30;
  fs::resize_file(path, size);
  EXPECT_THAT(load_error(path), HasSubstr("zeros.ply': the header says 'format ascii', but byte " + std::to_string(size - 1) +
                                          " of the file's " + std::to_string(size) + " is not text"));
}

TEST(MeshInput, HeaderWithoutEndIsRefusedWithinItsFirstMebibyte) {
  // In memory: two mebibytes of comments and never an end_header.
  std::string endless = "ply\nformat ascii 1.0\n";
  while (endless.size() < (2u << 20)) endless += "comment and more\n";
  EXPECT_THAT(parse_error(endless),
              HasSubstr("mesh 'm.ply': header has no 'end_header' line in its first 1048576 bytes"));
  // A file: a header line of two gigabytes of zeros.
  TempDir dir;
  const fs::path path = dir.write("endless.ply", "ply\nformat binary_little_endian 1.0\n");
  fs::resize_file(path, std::uintmax_t{2} << 30);
  EXPECT_THAT(load_error(path), HasSubstr("endless.ply': header has no 'end_header' line in its first 1048576 bytes"));
  // Two gigabytes of zeros are no PLY file at all.
  const fs::path zeros = dir.write("zeros.ply", "");
  fs::resize_file(zeros, std::uintmax_t{2} << 30);
  EXPECT_THAT(load_error(zeros), HasSubstr("zeros.ply': not a PLY file (first line is not 'ply')"));
  // A short file without end_header keeps its message.
  EXPECT_THAT(parse_error("ply\nformat ascii 1.0\n"), HasSubstr("header has no 'end_header' line"));
}

TEST(MeshInput, ObjWhoseEndIsBinaryIsRefusedBeforeItIsRead) {
  TempDir dir;
  const fs::path path = dir.write("zeros.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(load_error(path), "");
  const std::uintmax_t size = std::uintmax_t{2} << 30;
  fs::resize_file(path, size);
  EXPECT_THAT(load_error(path),
              HasSubstr("zeros.obj': byte " + std::to_string(size - 1) + " of the file's " + std::to_string(size) + " is not text"));
}

}  // namespace
}  // namespace utx::scene
