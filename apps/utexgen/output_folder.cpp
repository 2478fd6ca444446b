#include "apps/utexgen/output_folder.h"

#include <cerrno>
#include <chrono>
#include <ctime>
#include <fstream>
#include <system_error>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/atomic_file.h"
#include "nodes/bake/tile_staging.h"

namespace utx::app {
namespace {

namespace fs = std::filesystem;

std::string lock_errno_text(int error) { return std::generic_category().message(error); }

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::string read_holder(int fd) {
  std::string text;
  char buffer[512];
  ssize_t n;
  ::lseek(fd, 0, SEEK_SET);
  while ((n = ::read(fd, buffer, sizeof buffer)) > 0 && text.size() < 4096) text.append(buffer, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

}  // namespace

void create_output_folders(const std::vector<fs::path>& folders) {
  for (const fs::path& folder : folders) {
    std::error_code ec;
    const auto status = fs::status(folder, ec);
    if (fs::exists(status) && !fs::is_directory(status))
      throw OutputFolderError(2, "'" + folder.string() + "' is a file, not a folder (--out names the output folder)");
    // A link to nothing would be reported by create_directories as "File exists".
    if (!fs::exists(status) && fs::is_symlink(fs::symlink_status(folder, ec))) {
      const fs::path target = fs::read_symlink(folder, ec);
      throw OutputFolderError(2, "'" + folder.string() + "' is a symbolic link to '" + target.string() +
                                     "', which does not exist (create that folder, or name another --out)");
    }
    fs::create_directories(folder, ec);
    if (ec) throw OutputFolderError(1, "cannot create the folder '" + folder.string() + "': " + ec.message());
  }
}

OutputLock::OutputLock(const fs::path& out) : file_(out / kLockFileName) {
  create_output_folders({out});
  for (int attempt = 0; attempt < 16; ++attempt) {
    // Non-blocking: a FIFO in the lock's place must not stop the run here.
    fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NONBLOCK, 0644);
    const int open_error = errno;
    struct stat found {};
    const bool examined = fd_ >= 0 ? ::fstat(fd_, &found) == 0 : ::lstat(file_.c_str(), &found) == 0;
    if (examined && !S_ISREG(found.st_mode)) {
      // The folder is writable; something other than a file has taken the lock's place.
      if (fd_ >= 0) ::close(fd_);
      fd_ = -1;
      throw OutputFolderError(2, "the lock file '" + file_.string() + "' is " +
                                     (S_ISDIR(found.st_mode) ? "a folder" : "not a regular file") +
                                     " (utexgen keeps its lock there; remove it, or use another --out)");
    }
    if (fd_ < 0)
      throw OutputFolderError(1, "cannot write in the output folder '" + out.string() + "': " + lock_errno_text(open_error));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = read_holder(fd_);
      ::close(fd_);
      fd_ = -1;
      if (error == EWOULDBLOCK)
        throw OutputFolderError(2, "the output folder '" + out.string() + "' is in use by another utexgen run (" +
                                       (holder.empty() ? "holder unknown" : holder) + "; lock file " + file_.string() +
                                       "); wait for it to finish or use another --out");
      throw OutputFolderError(1, "cannot lock '" + file_.string() + "': " + lock_errno_text(error));
    }
    // A run that finished unlinks the file while we waited for it: lock the file now at the path.
    struct stat by_fd {}, by_path {};
    if (::fstat(fd_, &by_fd) == 0 && ::stat(file_.c_str(), &by_path) == 0 && by_fd.st_ino == by_path.st_ino &&
        by_fd.st_dev == by_path.st_dev)
      break;
    ::close(fd_);
    fd_ = -1;
  }
  if (fd_ < 0) throw OutputFolderError(1, "cannot lock '" + file_.string() + "': it keeps being replaced");
  taken_over_ = read_holder(fd_);
  const std::time_t now = std::time(nullptr);
  char since[32] = {};
  std::strftime(since, sizeof since, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const std::string line = "pid " + std::to_string(::getpid()) + " on host " + host_name() + " since " + since + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    throw OutputFolderError(1, "cannot write '" + file_.string() + "': " + lock_errno_text(error));
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(file_.c_str());  // before unlocking: a waiting run then re-opens a fresh file
  ::close(fd_);
}

std::vector<fs::path> remove_leftovers(const fs::path& out) {
  std::vector<fs::path> found;
  std::error_code ec;
  // Depth 0: OUT; 1: OUT/tiles, OUT/global, ...; 2: OUT/tiles/<id>, OUT/global/depth, ...
  for (auto it = fs::recursive_directory_iterator(out, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool folder = it->is_directory(ec);
    if (folder && nodes::bake::is_staging_folder_name(name)) {
      found.push_back(it->path());
      it.disable_recursion_pending();
    } else if (!folder && core::is_temporary_name(name)) {
      found.push_back(it->path());
    } else if (folder && it.depth() >= 2) {
      it.disable_recursion_pending();
    }
  }
  for (const fs::path& p : found) fs::remove_all(p, ec);
  return found;
}

}  // namespace utx::app
