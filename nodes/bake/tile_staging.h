#pragma once
// Atomic publication of a tile's files. Everything is written into a temporary sibling folder of
// the tile's output folder; commit() then
// - renames the whole folder into place when the output folder does not exist yet (one atomic
//   rename: the tile appears complete or not at all);
// - otherwise (a rerun, or other nodes' files already there) deletes the old commit marker first,
//   renames the new files in, removes stale files of the previous bake, and renames the marker
//   last. A tile folder without its marker is incomplete; an interrupted commit leaves exactly that.
// A staging folder that is never committed is removed by the destructor.

#include <filesystem>
#include <string>
#include <vector>

namespace utx::nodes::bake {

// Whether a folder name has the form of a staging folder (".<tile>.bake-<pid>-<n>"): the leftover
// of a killed run when no run holds the output folder.
bool is_staging_folder_name(const std::string& name);

class TileStaging {
 public:
  explicit TileStaging(std::filesystem::path output_dir);
  ~TileStaging();
  TileStaging(const TileStaging&) = delete;
  TileStaging& operator=(const TileStaging&) = delete;

  const std::filesystem::path& dir() const { return staging_; }
  // `files` are names inside dir(); `marker` (also inside dir()) is published last. `stale` says
  // whether a file already in the output folder belongs to a previous bake and must go.
  void commit(const std::vector<std::string>& files, const std::string& marker,
              bool (*stale)(const std::string& name, const std::string& tile_id), const std::string& tile_id);

 private:
  std::filesystem::path output_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace utx::nodes::bake
