#pragma once
// Which file of the served folder an HTTP request target names, and opening it, for `utexgen view`.
// A target is accepted only in its plain form: "/" then segments of printable ASCII (letters, digits,
// `-._~!$&'()*+,;=:@` and space, each byte possibly percent-encoded), no empty segment but a trailing
// one, no "." or ".." segment, no slash or backslash hidden in an encoding; everything else is a 400,
// however it would decode. The named file, with every symbolic link resolved, must be a regular
// file below the folder with every link resolved too (403 otherwise); the check is repeated on the
// opened descriptor, so swapping a folder for a link in between gains nothing.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace utx::app {

// The path a target names relative to the served folder ("viewer/index.html" for "/"), or why it is
// refused: `status` 400 and a message. The query ("?...") is ignored.
struct TargetPath {
  int status = 200;
  std::string message;
  std::filesystem::path relative;
};
TargetPath target_path(std::string_view target);

// An open regular file below the served folder, or the HTTP status and message saying why none.
class ServedFile {
 public:
  ServedFile() = default;
  ServedFile(ServedFile&& other) noexcept;
  ServedFile& operator=(ServedFile&& other) noexcept;
  ServedFile(const ServedFile&) = delete;
  ServedFile& operator=(const ServedFile&) = delete;
  ~ServedFile();

  int status = 0;  // 200 when open
  std::string message;
  std::filesystem::path path;  // with every link resolved
  std::uint64_t size = 0;
  int fd() const { return fd_; }  // -1 unless open

 private:
  friend ServedFile open_served_file(const std::filesystem::path&, std::string_view);
  int fd_ = -1;
};

// `canonical_root`: the served folder with every link resolved (std::filesystem::canonical).
ServedFile open_served_file(const std::filesystem::path& canonical_root, std::string_view target);

// Whether `path` is `root` or lies below it, component by component (both without links or dots).
bool is_within(const std::filesystem::path& path, const std::filesystem::path& root);

}  // namespace utx::app
