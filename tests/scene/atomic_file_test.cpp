// Checked atomic writes: a short write (file-size limit, as on a full disk) is an error naming the
// file and the system's cause, leaves neither a partial target nor a temporary file, and keeps an
// older target as it was.
#include <csignal>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include "core/atomic_file.h"
#include "scene/image_store.h"
#include "scene/image_write.h"
#include "tests/scene/temp_dir.h"

namespace utx::scene {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

// Lowers the soft file-size limit for its lifetime (SIGXFSZ ignored, so writes fail with EFBIG).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lowered{bytes, saved_.rlim_max};
    setrlimit(RLIMIT_FSIZE, &lowered);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_handler_);
  }

 private:
  rlimit saved_{};
  void (*previous_handler_)(int) = nullptr;
};

std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(AtomicFile, ShortWriteFailsNamingTheCauseAndKeepsTheOldFile) {
  TempDir dir;
  const auto target = dir.write("data.bin", "old content");
  const std::string big(200000, 'x');
  {
    FileSizeLimit limit(100000);
    try {
      core::write_file_atomically(target, [&](std::ostream& out) { out << big; });
      FAIL() << "expected FileWriteError";
    } catch (const core::FileWriteError& e) {
      EXPECT_THAT(e.what(), HasSubstr("cannot write '" + target.string() + "': File too large"));
    }
  }
  EXPECT_EQ(read_all(target), "old content");
  EXPECT_EQ(dir.count_files(), 1u) << "a temporary file was left behind";
}

TEST(AtomicFile, StampIsTheSizeAndChecksumOfWhatIsOnDisk) {
  TempDir dir;
  const auto target = dir / "data.bin";
  const core::FileStamp written = core::write_file_atomically_stamped(target, [](std::ostream& out) { out << std::string(300000, 'y') << "end"; });
  EXPECT_EQ(written.size, 300003u);
  const auto on_disk = core::stamp_of_file(target);
  ASSERT_TRUE(on_disk);
  EXPECT_EQ(*on_disk, written);
  dir.write("data.bin", std::string(300000, 'y') + "enD");  // same size, one byte different
  EXPECT_NE(core::stamp_of_file(target)->checksum, written.checksum);
  EXPECT_FALSE(core::stamp_of_file(dir / "missing.bin"));
  // The checksum is FNV-1a from the manifest basis, so checksums in existing manifests stay valid.
  dir.write("abc.bin", "abc");
  EXPECT_EQ(core::stamp_of_file(dir / "abc.bin")->checksum, 0xe16801510db89efdull);
}

TEST(AtomicFile, TemporaryNamesAreRecognisedAndNothingElse) {
  EXPECT_TRUE(core::is_temporary_name(core::temporary_sibling("/a/view_00001.exr").filename().string()));
  EXPECT_TRUE(core::is_temporary_name(core::temporary_sibling("/a/.utexgen-key").filename().string()));
  EXPECT_TRUE(core::is_temporary_name("run.tmp123_4.json"));
  EXPECT_FALSE(core::is_temporary_name("run.json"));
  EXPECT_FALSE(core::is_temporary_name("tile.tmp.obj"));
  EXPECT_FALSE(core::is_temporary_name("a.tmp12_.png"));
  EXPECT_FALSE(core::is_temporary_name("a.tmp12_3.tar.gz"));
  EXPECT_NE(core::temporary_sibling("/a/b.png"), core::temporary_sibling("/a/b.png"));
}

// Images are encoded in memory and written through the same checked writer: a full disk during
// an EXR depth map write is an error, not a hang inside the EXR library.
TEST(AtomicFile, ImageWriteThatDoesNotFitFailsWithTheCause) {
  TempDir dir;
  const auto target = dir / "depth.exr";
  const std::vector<float> depth(256 * 256, 3.5f);
  {
    FileSizeLimit limit(20000);
    try {
      write_image(target, 256, 256, 1, depth, Encoding::LinearFloat);
      FAIL() << "expected ImageError";
    } catch (const ImageError& e) {
      EXPECT_THAT(e.what(), HasSubstr("File too large"));
      EXPECT_THAT(e.what(), HasSubstr(target.string()));
    }
  }
  EXPECT_EQ(dir.count_files(), 0u);
  write_image(target, 256, 256, 1, depth, Encoding::LinearFloat);
  EXPECT_GT(std::filesystem::file_size(target), 256u * 256u * 4u);
}

}  // namespace
}  // namespace utx::scene
