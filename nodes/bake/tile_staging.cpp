#include "nodes/bake/tile_staging.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <system_error>

namespace utx::nodes::bake {
namespace {
std::atomic<unsigned> staging_counter{0};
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
  staging_ = parent / ("." + output_.filename().string() + ".bake-" + std::to_string(::getpid()) + "-" +
                       std::to_string(staging_counter.fetch_add(1)));
  std::filesystem::remove_all(staging_, ec);
  std::filesystem::create_directory(staging_, ec);
  if (ec) throw std::runtime_error(staging_.string() + ": cannot create the staging folder: " + ec.message());
}

TileStaging::~TileStaging() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
}

void TileStaging::commit(const std::vector<std::string>& files, const std::string& marker,
                         bool (*stale)(const std::string&, const std::string&), const std::string& tile_id) {
  std::error_code ec;
  if (!std::filesystem::exists(output_)) {
    std::filesystem::rename(staging_, output_, ec);
    if (!ec) {
      committed_ = true;
      return;
    }
    // Someone created the folder meanwhile: publish file by file.
  }
  std::filesystem::create_directories(output_, ec);
  if (ec) throw std::runtime_error(output_.string() + ": cannot create the tile folder: " + ec.message());
  std::filesystem::remove(output_ / marker, ec);
  for (const auto& name : files) {
    std::filesystem::rename(staging_ / name, output_ / name, ec);
    if (ec) throw std::runtime_error((output_ / name).string() + ": cannot publish the file: " + ec.message());
  }
  for (const auto& entry : std::filesystem::directory_iterator(output_)) {
    const std::string name = entry.path().filename().string();
    if (name != marker && std::find(files.begin(), files.end(), name) == files.end() && stale(name, tile_id))
      std::filesystem::remove(entry.path(), ec);
  }
  std::filesystem::rename(staging_ / marker, output_ / marker, ec);
  if (ec) throw std::runtime_error((output_ / marker).string() + ": cannot publish the file: " + ec.message());
  committed_ = true;
  std::filesystem::remove_all(staging_, ec);
}

}  // namespace utx::nodes::bake
