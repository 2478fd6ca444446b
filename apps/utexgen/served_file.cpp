#include "apps/utexgen/served_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

namespace utx::app {
namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The bytes a file name of the served folder may hold once decoded. Everything else (controls,
// slashes, backslashes, '%', '#', '?', quotes, bytes above 127 and so every overlong UTF-8 form) is
// refused rather than interpreted: the run writes no name outside this set.
bool allowed_in_segment(unsigned char c) {
  if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9')) return true;
  return std::strchr("-._~!$&'()*+,;=:@ ", c) != nullptr && c != '\0';
}

TargetPath refused(std::string message) { return {400, std::move(message), {}}; }

}  // namespace

TargetPath target_path(std::string_view target) {
  const std::string_view path = target.substr(0, target.find('?'));
  if (path.empty() || path[0] != '/') return refused("the request target is not a path starting with '/'");
  std::filesystem::path relative;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string_view raw = path.substr(start, end - start);
    const bool last = end == path.size();
    start = end + 1;
    if (raw.empty()) {
      if (last) break;  // a trailing slash: the folder's index.html
      return refused("the path has an empty segment ('//')");
    }
    std::string segment;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      unsigned char c = static_cast<unsigned char>(raw[i]);
      if (c == '%') {
        if (i + 2 >= raw.size()) return refused("the path has a truncated percent-encoding");
        const int high = hex_digit(raw[i + 1]);
        const int low = hex_digit(raw[i + 2]);
        if (high < 0 || low < 0) return refused("the path has an invalid percent-encoding");
        c = static_cast<unsigned char>(high * 16 + low);
        i += 2;
      }
      if (!allowed_in_segment(c)) return refused("the path holds a character no served file name has");
      segment += static_cast<char>(c);
    }
    if (segment == "." || segment == "..") return refused("the path has a '.' or '..' segment");
    relative /= segment;
  }
  if (relative.empty()) relative = std::filesystem::path("viewer") / "index.html";
  return {200, {}, relative};
}

bool is_within(const std::filesystem::path& path, const std::filesystem::path& root) {
  return std::mismatch(root.begin(), root.end(), path.begin(), path.end()).first == root.end();
}

ServedFile::ServedFile(ServedFile&& other) noexcept { *this = std::move(other); }

ServedFile& ServedFile::operator=(ServedFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    status = other.status;
    message = std::move(other.message);
    path = std::move(other.path);
    size = other.size;
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

ServedFile::~ServedFile() {
  if (fd_ >= 0) ::close(fd_);
}

ServedFile open_served_file(const std::filesystem::path& canonical_root, std::string_view target) {
  ServedFile served;
  const auto fail = [&served](int status, std::string message) {
    served.status = status;
    served.message = std::move(message);
    return std::move(served);
  };
  TargetPath named = target_path(target);
  if (named.status != 200) return fail(named.status, named.message);
  const std::string shown = named.relative.generic_string();

  std::error_code ec;
  std::filesystem::path file = std::filesystem::canonical(canonical_root / named.relative, ec);
  if (ec) return fail(404, shown + ": not found");
  if (std::filesystem::is_directory(file, ec)) {
    file = std::filesystem::canonical(file / "index.html", ec);
    if (ec) return fail(404, shown + ": a folder without index.html");
  }
  if (!is_within(file, canonical_root)) return fail(403, shown + ": leads outside the served folder");
  if (!std::filesystem::is_regular_file(file, ec)) return fail(404, shown + ": not a regular file");

  // O_NONBLOCK: a FIFO put in place since the check must not hold the open.
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) {
    const int error = errno;
    if (error == EACCES) return fail(403, shown + ": not readable");
    if (error == ENOENT || error == ELOOP) return fail(404, shown + ": not found");
    return fail(500, shown + ": cannot be opened: " + std::strerror(error));
  }
  served.fd_ = fd;
  struct stat info{};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) return fail(404, shown + ": not a regular file");
  // What was opened, wherever the path led by then (the kernel's answer; absent without /proc).
  const std::filesystem::path opened =
      std::filesystem::read_symlink(std::filesystem::path("/proc/self/fd") / std::to_string(fd), ec);
  if (!ec && !is_within(opened, canonical_root)) return fail(403, shown + ": leads outside the served folder");
  served.status = 200;
  served.path = file;
  served.size = static_cast<std::uint64_t>(info.st_size);
  return served;
}

}  // namespace utx::app
