#include "nodes/bake/tile_staging.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <system_error>

namespace utx::nodes::bake {
namespace {
std::atomic<unsigned> staging_counter{0};

// A fresh sibling name of the form is_staging_folder_name() recognises.
std::filesystem::path staging_folder_name(const std::filesystem::path& output) {
  const std::filesystem::path parent = output.parent_path().empty() ? "." : output.parent_path();
  return parent / ("." + output.filename().string() + ".bake-" + std::to_string(::getpid()) + "-" +
                   std::to_string(staging_counter.fetch_add(1)));
}
}

bool is_staging_folder_name(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return false;
  const std::size_t at = name.rfind(".bake-");
  if (at == std::string::npos || at == 0) return false;
  const std::string rest = name.substr(at + 6);  // <pid>-<n>
  const std::size_t dash = rest.find('-');
  const auto digits = [](const std::string& t) {
    return !t.empty() && std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  return dash != std::string::npos && digits(rest.substr(0, dash)) && digits(rest.substr(dash + 1));
}

TileStaging::TileStaging(std::filesystem::path output_dir) : output_(std::move(output_dir)) {
  if (output_.empty()) throw std::invalid_argument("tile output folder is empty");
  if (!output_.has_filename()) output_ = output_.parent_path();
  const std::filesystem::path parent = output_.parent_path().empty() ? "." : output_.parent_path();
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw std::runtime_error(parent.string() + ": cannot create the folder: " + ec.message());
  staging_ = staging_folder_name(output_);
  std::filesystem::remove_all(staging_, ec);
  std::filesystem::create_directory(staging_, ec);
  if (ec) throw std::runtime_error(staging_.string() + ": cannot create the staging folder: " + ec.message());
}

TileStaging::~TileStaging() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
}

namespace {

// Puts `incoming` where `current` is; afterwards `incoming` names the old folder.
void swap_folders(const std::filesystem::path& incoming, const std::filesystem::path& current) {
#ifdef RENAME_EXCHANGE
  if (::renameat2(AT_FDCWD, incoming.c_str(), AT_FDCWD, current.c_str(), RENAME_EXCHANGE) == 0) return;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw std::runtime_error(current.string() + ": cannot replace the tile folder: " + std::strerror(errno));
#endif
  const std::filesystem::path retired = staging_folder_name(current);
  std::error_code ec;
  std::filesystem::rename(current, retired, ec);
  if (ec) throw std::runtime_error(current.string() + ": cannot move the old tile folder aside: " + ec.message());
  std::filesystem::rename(incoming, current, ec);
  if (ec) throw std::runtime_error(current.string() + ": cannot publish the tile folder: " + ec.message());
  std::filesystem::rename(retired, incoming, ec);
  if (ec) std::filesystem::remove_all(retired, ec);
}

}  // namespace

void TileStaging::commit(const std::vector<std::string>& files, bool (*stale)(const std::string&, const std::string&),
                         const std::string& tile_id) {
  std::error_code ec;
  if (!std::filesystem::exists(output_)) {
    std::filesystem::rename(staging_, output_, ec);
    if (!ec) {
      committed_ = true;
      return;
    }
    // Someone created the folder meanwhile: replace it like a rerun does.
  }
  for (const auto& entry : std::filesystem::directory_iterator(output_, ec)) {
    const std::string name = entry.path().filename().string();
    if (std::find(files.begin(), files.end(), name) != files.end() || stale(name, tile_id)) continue;
    if (std::filesystem::exists(staging_ / name)) continue;
    std::filesystem::create_hard_link(entry.path(), staging_ / name, ec);
    if (ec) std::filesystem::copy(entry.path(), staging_ / name, std::filesystem::copy_options::recursive, ec);
    if (ec) throw std::runtime_error(entry.path().string() + ": cannot carry the file into the new tile folder: " + ec.message());
  }
  if (ec) throw std::runtime_error(output_.string() + ": cannot list the tile folder: " + ec.message());
  swap_folders(staging_, output_);
  committed_ = true;
  std::filesystem::remove_all(staging_, ec);
}

}  // namespace utx::nodes::bake
