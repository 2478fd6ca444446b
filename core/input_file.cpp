#include "core/input_file.h"

#include <cerrno>
#include <cstring>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace utx::core {
namespace {

std::string system_reason(int error) { return std::strerror(error); }

// What a file of this mode is, when it is not a regular file.
std::string mode_problem(mode_t mode) {
  if (S_ISREG(mode)) return {};
  if (S_ISDIR(mode)) return "is a folder, not a file";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a regular file";
  if (S_ISCHR(mode)) return "is a character device, not a regular file";
  if (S_ISBLK(mode)) return "is a block device, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

// Why stat(2) of `path` failed with `error`.
std::string stat_problem(const std::filesystem::path& path, int error) {
  if (error == ELOOP) return "is a symbolic link that loops (" + system_reason(error) + ")";
  if (error == ENOENT) {
    struct stat link {};
    if (::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
      std::vector<char> target(4096);
      const ssize_t n = ::readlink(path.c_str(), target.data(), target.size() - 1);
      const std::string to = n > 0 ? " to '" + std::string(target.data(), static_cast<std::size_t>(n)) + "'" : "";
      return "is a symbolic link" + to + ", which does not exist";
    }
    return "does not exist";
  }
  return "cannot be read (" + system_reason(error) + ")";
}

class InputDescriptor {
 public:
  explicit InputDescriptor(int fd) : fd_(fd) {}
  ~InputDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  InputDescriptor(const InputDescriptor&) = delete;
  InputDescriptor& operator=(const InputDescriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// Opened without blocking: the open of a FIFO with no writer would otherwise wait for ever.
int open_for_reading(const std::filesystem::path& path) { return ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC); }

bool is_text_byte(unsigned char c) { return c >= 0x20 ? c != 0x7f : (c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'); }

}  // namespace

std::string input_file_problem(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return stat_problem(path, errno);
  return mode_problem(st.st_mode);
}

std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes, std::string& text) {
  text.clear();
  const InputDescriptor fd(open_for_reading(path));
  if (fd.get() < 0) {
    const int error = errno;
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return stat_problem(path, errno);
    return "cannot be opened (" + system_reason(error) + ")";
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) return "cannot be read (" + system_reason(errno) + ")";
  if (std::string kind = mode_problem(st.st_mode); !kind.empty()) return kind;
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes)
    return "is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(max_bytes) + " bytes";
  text.resize(static_cast<std::size_t>(size));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::read(fd.get(), text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return "cannot be read (" + system_reason(errno) + ")";
    if (n == 0) break;  // shrank since fstat: what there is
    done += static_cast<std::size_t>(n);
  }
  text.resize(done);
  return {};
}

std::optional<std::uintmax_t> binary_byte_near_end(const std::filesystem::path& path, std::size_t tail_bytes) {
  const InputDescriptor fd(open_for_reading(path));
  struct stat st {};
  if (fd.get() < 0 || ::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  const std::uintmax_t start = size > tail_bytes ? size - tail_bytes : 0;
  std::vector<unsigned char> tail(static_cast<std::size_t>(size - start));
  std::size_t done = 0;
  while (done < tail.size()) {
    const ssize_t n = ::pread(fd.get(), tail.data() + done, tail.size() - done, static_cast<off_t>(start + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  for (std::size_t i = done; i-- > 0;)
    if (!is_text_byte(tail[i])) return start + i;
  return std::nullopt;
}

}  // namespace utx::core
