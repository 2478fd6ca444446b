#pragma once
// Cameras from the exports of other SfM tools, as views: VisualSFM's NVM (scene/nvm.h) and
// Bundler's bundle.out with its list file (scene/bundler.h). Neither file holds the image size or
// a principal point, so every photo's header is read: the principal point is its centre.

#include <filesystem>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace utx::scene {

// Photos are `images_dir / name` when images_dir is given, else the name resolved against the
// NVM file's folder (as texrecon and VisualSFM do). Views are sorted by name. Appends a problem
// for every malformed line (file:line) and every photo that cannot be opened.
std::vector<View> read_nvm_model(const std::filesystem::path& nvm_file, const std::filesystem::path& images_dir,
                                 std::vector<std::string>& problems);

// The same for Bundler: photos are `images_dir / name`, else the list's path resolved against the
// list file's folder. Registered cameras only (f > 0).
std::vector<View> read_bundler_model(const std::filesystem::path& bundle_file, const std::filesystem::path& list_file,
                                     const std::filesystem::path& images_dir, std::vector<std::string>& problems);

// The list file Bundler and COLMAP put beside `bundle_file`: `<stem>.list.txt`, then for
// `<prefix>.bundle.out` `<prefix>.list.txt` (COLMAP's pair), then `list.txt` (Bundler's). Empty
// when none exists.
std::filesystem::path find_bundler_list(const std::filesystem::path& bundle_file);

}  // namespace utx::scene
