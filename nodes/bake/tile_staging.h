#pragma once
// Atomic publication of a tile's files. Everything is written into a temporary sibling folder of
// the tile's output folder; commit() then puts that folder in place of the tile's folder:
// - one rename when the tile's folder does not exist yet;
// - otherwise (a rerun) the files of the old folder that are not this bake's (the stored inputs
//   key, other nodes' files) are linked into the staging folder first, and the two folders are
//   exchanged in one step (renameat2 RENAME_EXCHANGE) where the file system supports it, or
//   through two renames where it does not, in which case the tile's folder is absent for a moment.
// Either way a reader, or a run killed at any point, sees the old tile, the new tile or no tile,
// never a mix. The old folder ends under a staging name, which remove_leftovers() recognises.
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
  // `files` are this bake's names inside dir(). `stale` says whether a file already in the output
  // folder belongs to a previous bake, and is therefore not carried over.
  void commit(const std::vector<std::string>& files, bool (*stale)(const std::string& name, const std::string& tile_id),
              const std::string& tile_id);

 private:
  std::filesystem::path output_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace utx::nodes::bake
