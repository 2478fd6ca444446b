#include "nodes/tileset/stale_contents.h"

#include <stdexcept>
#include <system_error>
#include <vector>

#include "core/atomic_file.h"
#include "scene/tile_id.h"

namespace utx::nodes::tileset {
namespace {

namespace fs = std::filesystem;

bool all_in(std::string_view text, std::string_view allowed) {
  return text.find_first_not_of(allowed) == std::string_view::npos;
}

// L<k>.glb, k without leading zeros.
bool is_level_name(std::string_view name) {
  if (name.size() < 6 || name.front() != 'L' || !name.ends_with(".glb")) return false;
  const std::string_view digits = name.substr(1, name.size() - 5);
  return !digits.empty() && (digits.front() != '0' || digits == "0") && all_in(digits, "0123456789");
}

// r followed by quadrant digits 0-3, .glb.
bool is_merged_name(std::string_view name) {
  if (name.size() < 5 || name.front() != 'r' || !name.ends_with(".glb")) return false;
  return all_in(name.substr(1, name.size() - 5), "0123");
}

// The target name an atomic write's temporary stands for: <stem>.tmp<pid>_<n><ext> -> <stem><ext>.
std::string target_of_temporary(const std::string& name) {
  const std::size_t at = name.rfind(".tmp");
  const std::size_t dot = name.find('.', at + 1);
  return name.substr(0, at) + (dot == std::string::npos ? "" : name.substr(dot));
}

bool is_own_file_name(const std::string& name, bool (*own)(std::string_view)) {
  return own(name) || (core::is_temporary_name(name) && own(target_of_temporary(name)));
}

std::vector<fs::path> folder_entries(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  fs::directory_iterator it(dir, ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) out.push_back(it->path());
  if (ec) throw std::runtime_error(dir.string() + ": cannot list the folder to remove stale tileset contents: " + ec.message());
  return out;
}

bool is_regular_file_here(const fs::path& path) {
  std::error_code ec;
  return fs::symlink_status(path, ec).type() == fs::file_type::regular;
}

void remove_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::remove(path, ec) && ec)
    throw std::runtime_error(path.string() + ": cannot remove this stale tileset content: " + ec.message());
}

}  // namespace

bool is_tileset_content_name(const std::string& relative) {
  const fs::path p(relative);
  std::vector<std::string> parts;
  for (const auto& part : p) parts.push_back(part.string());
  if (parts.size() == 3 && parts[0] == "tiles" && scene::tile_id_problem(parts[1]).empty())
    return is_own_file_name(parts[2], is_level_name);
  if (parts.size() == 2 && parts[0] == "merged") return is_own_file_name(parts[1], is_merged_name);
  return false;
}

std::size_t remove_stale_contents(const fs::path& out_dir, const std::set<std::string>& referenced) {
  std::size_t removed = 0;
  const auto remove_unreferenced = [&](const fs::path& file, const std::string& folder) {
    const std::string relative = folder + "/" + file.filename().string();
    if (referenced.count(relative) || !is_regular_file_here(file) || !is_tileset_content_name(relative)) return false;
    remove_file(file);
    ++removed;
    return true;
  };
  for (const fs::path& tile_dir : folder_entries(out_dir / "tiles")) {
    std::error_code ec;
    if (fs::symlink_status(tile_dir, ec).type() != fs::file_type::directory) continue;
    bool removed_here = false;
    const std::string folder = "tiles/" + tile_dir.filename().string();
    for (const fs::path& file : folder_entries(tile_dir)) removed_here = remove_unreferenced(file, folder) || removed_here;
    // Only a folder this emptied goes (a tile that left the run); one that holds anything else stays.
    if (removed_here && fs::is_empty(tile_dir, ec) && !ec && !fs::remove(tile_dir, ec) && ec)
      throw std::runtime_error(tile_dir.string() + ": cannot remove this emptied folder of a stale tile: " + ec.message());
  }
  for (const fs::path& file : folder_entries(out_dir / "merged")) remove_unreferenced(file, "merged");
  return removed;
}

}  // namespace utx::nodes::tileset
