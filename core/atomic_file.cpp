#include "core/atomic_file.h"

#include <array>
#include <atomic>
#include <cerrno>
#include <cctype>
#include <cstring>
#include <streambuf>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "core/hash.h"

namespace utx::core {
namespace {

std::string errno_text(int error) { return std::generic_category().message(error); }

[[noreturn]] void fail_write(const std::filesystem::path& target, const std::string& why) {
  throw FileWriteError("cannot write '" + target.string() + "': " + why);
}

// Writes through to a file descriptor, keeping the first error; counts what it wrote and, when
// asked, checksums it.
class FdStreambuf : public std::streambuf {
 public:
  FdStreambuf(int fd, bool checksum) : fd_(fd), checksum_bytes_(checksum) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  int error() const { return error_; }
  FileStamp stamp() const { return {size_, checksum_.value()}; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n >= static_cast<std::streamsize>(buffer_.size())) {
      if (!drain() || !write_all(s, static_cast<std::size_t>(n))) return 0;
      return n;
    }
    return std::streambuf::xsputn(s, n);
  }

 private:
  bool drain() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return write_all(buffer_.data(), n);
  }
  bool write_all(const char* data, std::size_t n) {
    if (error_ != 0) return false;
    if (checksum_bytes_) checksum_.add_bytes(data, n);
    while (n > 0) {
      const ssize_t written = ::write(fd_, data, n);
      if (written < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      if (written == 0) {  // not expected from a regular file; never loop forever on it
        error_ = EIO;
        return false;
      }
      data += written;
      n -= static_cast<std::size_t>(written);
      size_ += static_cast<std::uint64_t>(written);
    }
    return true;
  }

  int fd_;
  bool checksum_bytes_;
  int error_ = 0;
  std::uint64_t size_ = 0;
  Fnv1a64 checksum_{Fnv1a64::kManifestBasis};
  std::array<char, 1 << 16> buffer_{};
};

void sync_folder(const std::filesystem::path& target) {
  const std::filesystem::path folder = target.parent_path().empty() ? "." : target.parent_path();
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the rename is done; only its durability across a power cut is at stake
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::filesystem::path temporary_sibling(const std::filesystem::path& target) {
  static std::atomic<unsigned long> counter{0};
  const std::string unique = ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  std::filesystem::path temp = target;
  temp.replace_filename(target.stem().string() + unique + target.extension().string());
  return temp;
}

bool is_temporary_name(const std::string& filename) {
  // <stem>.tmp<digits>_<digits>[<extension>]
  for (std::size_t at = filename.find(".tmp"); at != std::string::npos; at = filename.find(".tmp", at + 1)) {
    std::size_t i = at + 4;
    const std::size_t pid_start = i;
    while (i < filename.size() && std::isdigit(static_cast<unsigned char>(filename[i]))) ++i;
    if (i == pid_start || i >= filename.size() || filename[i] != '_') continue;
    const std::size_t counter_start = ++i;
    while (i < filename.size() && std::isdigit(static_cast<unsigned char>(filename[i]))) ++i;
    if (i == counter_start) continue;
    if (i == filename.size() || (filename[i] == '.' && filename.find('.', i + 1) == std::string::npos)) return true;
  }
  return false;
}

void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  std::error_code ignored;
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    std::filesystem::remove(temporary, ignored);
    fail_write(target, errno_text(error));
  }
  ::close(fd);
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    std::filesystem::remove(temporary, ignored);
    fail_write(target, "renaming the finished temporary file into place failed: " + ec.message());
  }
  sync_folder(target);
}

namespace {

FileStamp write_atomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write,
                           Durability durability, bool checksum) {
  const std::filesystem::path temp = temporary_sibling(target);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail_write(target, errno_text(errno));
  FileStamp stamp;
  try {
    FdStreambuf buffer(fd, checksum);
    std::ostream out(&buffer);
    write(out);
    out.flush();
    if (buffer.error() != 0) fail_write(target, errno_text(buffer.error()));
    if (!out) fail_write(target, "the writer failed");
    if (durability == Durability::Synced && ::fsync(fd) != 0) fail_write(target, errno_text(errno));
    stamp = buffer.stamp();
  } catch (...) {
    ::close(fd);
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw;
  }
  if (::close(fd) != 0) {
    const int error = errno;
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    fail_write(target, errno_text(error));
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    fail_write(target, "renaming the finished temporary file into place failed: " + ec.message());
  }
  if (durability == Durability::Synced) sync_folder(target);
  return stamp;
}

}  // namespace

void write_file_atomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write,
                           Durability durability) {
  write_atomically(target, write, durability, /*checksum=*/false);
}

FileStamp write_file_atomically_stamped(const std::filesystem::path& target,
                                        const std::function<void(std::ostream&)>& write) {
  return write_atomically(target, write, Durability::Synced, /*checksum=*/true);
}

std::optional<FileStamp> stamp_of_file(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  FileStamp stamp;
  Fnv1a64 checksum(Fnv1a64::kManifestBasis);
  std::array<char, 1 << 16> buffer{};
  while (true) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      return std::nullopt;
    }
    if (n == 0) break;
    checksum.add_bytes(buffer.data(), static_cast<std::size_t>(n));
    stamp.size += static_cast<std::uint64_t>(n);
  }
  ::close(fd);
  stamp.checksum = checksum.value();
  return stamp;
}

}  // namespace utx::core
