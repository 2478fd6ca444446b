#include "scene/camera_exports.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <tbb/parallel_for.h>

#include "scene/bundler.h"
#include "scene/image_store.h"
#include "scene/nvm.h"

namespace utx::scene {
namespace {

bool read_whole_file(const std::filesystem::path& file, std::string& text, std::vector<std::string>& problems) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    problems.push_back(file.string() + ": " + (std::filesystem::exists(file, ec) ? "not a file" : "does not exist"));
    return false;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    problems.push_back(file.string() + ": cannot open");
    return false;
  }
  std::ostringstream content;
  content << in.rdbuf();  // an empty file sets failbit here and leaves the text empty, which the parsers report
  text = content.str();
  return true;
}

// The photo of a camera that brings no image size: its header gives width and height, its centre
// the principal point. Headers are opened in parallel; problems are kept in camera order.
struct PendingView {
  std::string name;
  std::filesystem::path image;
  Intrinsics intrinsics;  // everything but the size and principal point
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  std::string where;      // file:line of the camera
};

std::vector<View> complete_views(std::vector<PendingView>& pending, std::vector<std::string>& problems) {
  std::vector<std::string> per_view(pending.size());
  std::vector<char> usable(pending.size(), 0);
  tbb::parallel_for(std::size_t{0}, pending.size(), [&](std::size_t i) {
    try {
      const ImageInfo info = probe_image(pending[i].image);
      Intrinsics& in = pending[i].intrinsics;
      in.width = info.width;
      in.height = info.height;
      in.cx = info.width / 2.0;
      in.cy = info.height / 2.0;
      usable[i] = 1;
    } catch (const ImageError& e) {
      per_view[i] = pending[i].where + ": photo of camera '" + pending[i].name + "': " + e.what();
    }
  });
  std::vector<View> views;
  for (std::size_t i = 0; i < pending.size(); ++i) {
    if (!per_view[i].empty()) problems.push_back(std::move(per_view[i]));
    if (!usable[i]) continue;
    views.push_back({pending[i].name, pending[i].image, Camera(pending[i].intrinsics, pending[i].rotation, pending[i].translation)});
  }
  std::sort(views.begin(), views.end(), [](const View& a, const View& b) { return a.name < b.name; });
  return views;
}

std::filesystem::path photo_path(const std::string& name, const std::filesystem::path& images_dir,
                                 const std::filesystem::path& beside) {
  if (!images_dir.empty()) return images_dir / name;
  const std::filesystem::path p(name);
  return p.is_absolute() ? p : beside / p;
}

}  // namespace

std::vector<View> read_nvm_model(const std::filesystem::path& nvm_file, const std::filesystem::path& images_dir,
                                 std::vector<std::string>& problems) {
  std::string text;
  if (!read_whole_file(nvm_file, text, problems)) return {};
  const std::vector<NvmCamera> cameras = parse_nvm(text, nvm_file.string(), problems);
  std::vector<PendingView> pending;
  for (const NvmCamera& c : cameras) {
    PendingView p;
    p.name = c.name;
    p.image = photo_path(c.name, images_dir, nvm_file.parent_path());
    p.intrinsics.model = CameraModel::SimplePinhole;
    p.intrinsics.fx = p.intrinsics.fy = c.focal;
    p.rotation = c.rotation;
    p.translation = -(c.rotation * c.center);
    p.where = nvm_file.string() + ":" + std::to_string(c.line);
    pending.push_back(std::move(p));
  }
  return complete_views(pending, problems);
}

std::vector<View> read_bundler_model(const std::filesystem::path& bundle_file, const std::filesystem::path& list_file,
                                     const std::filesystem::path& images_dir, std::vector<std::string>& problems) {
  std::string bundle, list;
  const bool have_bundle = read_whole_file(bundle_file, bundle, problems);
  if (list_file.empty()) {
    problems.push_back(bundle_file.string() + ": no image list beside it (" + bundle_file.stem().string() +
                       ".list.txt or list.txt); name it with --bundler-list or scene.json's \"cameras.list\"");
    return {};
  }
  if (!read_whole_file(list_file, list, problems) || !have_bundle) return {};
  const std::vector<BundlerCamera> cameras = parse_bundler(bundle, bundle_file.string(), list, list_file.string(), problems);
  std::vector<PendingView> pending;
  for (const BundlerCamera& c : cameras) {
    PendingView p;
    p.name = c.name;
    p.image = photo_path(c.name, images_dir, list_file.parent_path());
    const bool distorted = c.k1 != 0 || c.k2 != 0;
    p.intrinsics.model = distorted ? CameraModel::Radial : CameraModel::SimplePinhole;
    p.intrinsics.fx = p.intrinsics.fy = c.focal;
    p.intrinsics.k1 = c.k1;
    p.intrinsics.k2 = c.k2;
    p.rotation = c.rotation;
    p.translation = c.translation;
    p.where = bundle_file.string() + ":" + std::to_string(c.line);
    pending.push_back(std::move(p));
  }
  return complete_views(pending, problems);
}

std::filesystem::path find_bundler_list(const std::filesystem::path& bundle_file) {
  std::error_code ec;
  const std::filesystem::path folder = bundle_file.parent_path();
  const std::string stem = bundle_file.stem().string();
  std::vector<std::filesystem::path> candidates = {folder / (stem + ".list.txt")};
  // COLMAP names the pair <prefix>.bundle.out and <prefix>.list.txt.
  constexpr std::string_view kBundle = ".bundle";
  if (stem.size() > kBundle.size() && stem.ends_with(kBundle))
    candidates.push_back(folder / (stem.substr(0, stem.size() - kBundle.size()) + ".list.txt"));
  candidates.push_back(folder / "list.txt");
  for (const std::filesystem::path& candidate : candidates)
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  return {};
}

}  // namespace utx::scene
