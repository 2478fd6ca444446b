// What an input file must be before anything reads it: each kind of file that is not a regular
// file is named, a file over its limit is refused before a byte is read (sparse files of gigabytes
// cost no disk), and a text file's binary end is found without reading the file.
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/input_file.h"

namespace utx::core {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class InputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("utexgen_input_file_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& content) const {
    std::ofstream(dir_ / name, std::ios::binary) << content;
    return dir_ / name;
  }
  fs::path sparse(const std::string& name, const std::string& start, std::uintmax_t size) const {
    const fs::path p = write(name, start);
    fs::resize_file(p, size);
    return p;
  }
  fs::path dir_;
};

TEST_F(InputFile, EveryKindOfFileThatIsNotARegularFileIsNamed) {
  EXPECT_EQ(input_file_problem(write("plain", "x")), "");
  fs::create_symlink(dir_ / "plain", dir_ / "link_to_plain");
  EXPECT_EQ(input_file_problem(dir_ / "link_to_plain"), "");

  EXPECT_EQ(input_file_problem(dir_ / "absent"), "does not exist");
  fs::create_symlink(dir_ / "nowhere", dir_ / "dangling");
  EXPECT_EQ(input_file_problem(dir_ / "dangling"), "is a symbolic link to '" + (dir_ / "nowhere").string() + "', which does not exist");
  fs::create_symlink(dir_ / "loop", dir_ / "loop");
  EXPECT_THAT(input_file_problem(dir_ / "loop"), HasSubstr("is a symbolic link that loops"));
  fs::create_directories(dir_ / "folder");
  EXPECT_EQ(input_file_problem(dir_ / "folder"), "is a folder, not a file");
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(input_file_problem(dir_ / "fifo"), "is a FIFO (named pipe), not a regular file");
  fs::create_symlink("/dev/zero", dir_ / "zero");
  EXPECT_EQ(input_file_problem(dir_ / "zero"), "is a character device, not a regular file");

  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(s, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string socket_path = (dir_ / "socket").string();
  ASSERT_LT(socket_path.size(), sizeof address.sun_path);
  socket_path.copy(address.sun_path, socket_path.size());
  ASSERT_EQ(::bind(s, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  EXPECT_EQ(input_file_problem(dir_ / "socket"), "is a socket, not a regular file");
  ::close(s);
}

TEST_F(InputFile, ReadingRefusesWhatIsNotARegularFileWithoutBlocking) {
  std::string text = "left over";
  EXPECT_EQ(read_input_file(write("small", "{}\n"), 16, text), "");
  EXPECT_EQ(text, "{}\n");
  EXPECT_EQ(read_input_file(dir_ / "absent", 16, text), "does not exist");
  EXPECT_EQ(text, "");
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);  // no writer: a blocking open would wait for ever
  EXPECT_EQ(read_input_file(dir_ / "fifo", 16, text), "is a FIFO (named pipe), not a regular file");
  EXPECT_EQ(read_input_file("/dev/zero", 16, text), "is a character device, not a regular file");
  fs::create_directories(dir_ / "folder");
  EXPECT_EQ(read_input_file(dir_ / "folder", 16, text), "is a folder, not a file");
  fs::create_symlink(dir_ / "loop", dir_ / "loop");
  EXPECT_THAT(read_input_file(dir_ / "loop", 16, text), HasSubstr("is a symbolic link that loops"));
}

TEST_F(InputFile, AFileOverTheLimitIsRefusedBeforeItIsRead) {
  std::string text;
  EXPECT_EQ(read_input_file(write("exact", "0123456789"), 10, text), "");
  EXPECT_EQ(text, "0123456789");
  EXPECT_EQ(read_input_file(write("over", "0123456789!"), 10, text), "is 11 bytes, more than the limit of 10 bytes");
  const fs::path huge = sparse("huge", "{", std::uintmax_t{8} << 30);
  EXPECT_EQ(read_input_file(huge, 16u << 20, text), "is 8589934592 bytes, more than the limit of 16777216 bytes");
  EXPECT_EQ(text, "");
}

TEST_F(InputFile, BinaryBytesAtTheEndOfATextFileAreFound) {
  EXPECT_EQ(binary_byte_near_end(write("text", "v 0 0 0\r\n\tf 1 2 3\n  \f\v"), 4096), std::nullopt);
  EXPECT_EQ(binary_byte_near_end(write("utf8", "# caf\xc3\xa9\n"), 4096), std::nullopt);
  EXPECT_EQ(binary_byte_near_end(write("empty", ""), 4096), std::nullopt);
  EXPECT_EQ(binary_byte_near_end(write("nul", std::string("v 0 0 0\n\0\n", 10)), 4096), 8u);
  EXPECT_EQ(binary_byte_near_end(write("escape", "v 0 0 0\n\x1b[0m\n"), 4096), 8u);
  // Gigabytes of zeros after a text file: the last zero is found in the tail alone.
  const std::uintmax_t size = std::uintmax_t{2} << 30;
  EXPECT_EQ(binary_byte_near_end(sparse("zeros", "v 0 0 0\n", size), 4096), size - 1);
  // A binary byte before the tail looked at is not seen: the check is of the end only.
  EXPECT_EQ(binary_byte_near_end(write("early", std::string("\0", 1) + std::string(100, 'x')), 16), std::nullopt);
  EXPECT_EQ(binary_byte_near_end("/dev/zero", 4096), std::nullopt);
}

}  // namespace
}  // namespace utx::core
