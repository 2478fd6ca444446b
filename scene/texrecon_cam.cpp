#include "scene/texrecon_cam.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <Eigen/Dense>

#include "core/atomic_file.h"
#include "core/input_file.h"
#include "scene/image_store.h"

namespace utx::scene {
namespace {

bool is_image_extension(std::string ext) {
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".exr";
}

bool read_numbers(const std::string& line, std::size_t expected, std::vector<double>& out) {
  std::istringstream words(line);
  std::string token;
  out.clear();
  while (words >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return out.size() == expected;
}

std::string format_double(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

}  // namespace

std::vector<View> read_cam_folder(const std::filesystem::path& dir, std::vector<std::string>& problems) {
  std::vector<std::filesystem::path> images;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    problems.push_back(dir.string() + ": not a folder");
    return {};
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (is_image_extension(entry.path().extension().string()) && std::filesystem::exists(std::filesystem::path(entry.path()).replace_extension(".cam")))
      images.push_back(entry.path());
  std::sort(images.begin(), images.end());
  if (images.empty()) problems.push_back(dir.string() + ": no image with a .cam file beside it");

  std::vector<View> views;
  for (const std::filesystem::path& image : images) {
    const std::filesystem::path cam_file = std::filesystem::path(image).replace_extension(".cam");
    if (const std::string problem = core::input_file_problem(cam_file); !problem.empty()) {
      problems.push_back(cam_file.string() + ": " + problem);
      continue;
    }
    std::ifstream cam_in(cam_file);
    std::string line1, line2;
    if (!cam_in || !std::getline(cam_in, line1)) {
      problems.push_back(cam_file.string() + ": cannot read");
      continue;
    }
    std::getline(cam_in, line2);
    std::vector<double> pose, intr;
    bool ok = true;
    if (!read_numbers(line1, 12, pose)) {
      problems.push_back(cam_file.string() + ":1: expected 12 numbers 'tx ty tz r00 .. r22', got '" + line1 + "'");
      ok = false;
    }
    if (!read_numbers(line2, 6, intr)) {
      // Older files omit paspect/ppx/ppy: f d0 d1 only.
      if (read_numbers(line2, 3, intr)) {
        intr.insert(intr.end(), {1.0, 0.5, 0.5});
      } else {
        problems.push_back(cam_file.string() + ":2: expected 'f d0 d1 paspect ppx ppy', got '" + line2 + "'");
        ok = false;
      }
    }
    if (!ok) continue;
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = pose[3 + 3 * r + c];
    const Eigen::Vector3d t(pose[0], pose[1], pose[2]);
    const double orthogonality_error = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orthogonality_error > 1e-5 || R.determinant() < 0) {
      problems.push_back(cam_file.string() + ":1: rotation is not orthonormal with determinant +1 (|R R^T - I| = " +
                         std::to_string(orthogonality_error) + ", det = " + std::to_string(R.determinant()) + ")");
      ok = false;
    }
    const double f = intr[0], d0 = intr[1], d1 = intr[2], paspect = intr[3];
    if (!(f > 0)) {
      problems.push_back(cam_file.string() + ":2: focal length must be positive, got " + format_double(f));
      ok = false;
    }
    if (!(paspect > 0)) {
      problems.push_back(cam_file.string() + ":2: pixel aspect must be positive, got " + format_double(paspect));
      ok = false;
    }
    ImageInfo info;
    try {
      info = probe_image(image);
    } catch (const ImageError& e) {
      problems.push_back(e.what());
      ok = false;
    }
    if (!ok) continue;
    Intrinsics in;
    in.width = info.width;
    in.height = info.height;
    // Focal length normalised by the larger side, applied to the axis of that side; paspect = fy/fx.
    if (info.width >= info.height) {
      in.fx = f * info.width;
      in.fy = in.fx * paspect;
    } else {
      in.fy = f * info.height;
      in.fx = in.fy / paspect;
    }
    in.cx = intr[4] * info.width;
    in.cy = intr[5] * info.height;
    in.k1 = d0;
    in.k2 = d1;
    const bool distorted = d0 != 0 || d1 != 0;
    in.model = !distorted ? CameraModel::Pinhole : (paspect == 1 ? CameraModel::Radial : CameraModel::OpenCV);
    views.push_back({image.filename().string(), image, Camera(in, R, t)});
  }
  return views;
}

std::vector<View> read_cam_folder(const std::filesystem::path& dir) {
  std::vector<std::string> problems;
  std::vector<View> views = read_cam_folder(dir, problems);
  if (!problems.empty()) {
    std::string message = "camera folder '" + dir.string() + "' has " + std::to_string(problems.size()) + " problem(s):";
    for (const std::string& p : problems) message += "\n  " + p;
    throw SceneError(message);
  }
  return views;
}

void write_cam_folder(const std::vector<View>& views, const std::filesystem::path& dir) {
  for (const View& v : views) {
    const Intrinsics& in = v.camera.intrinsics();
    if (in.p1 != 0 || in.p2 != 0)
      throw SceneError("view '" + v.name + "': tangential distortion (p1, p2) cannot be written to a .cam file");
  }
  std::filesystem::create_directories(dir);
  for (const View& v : views) {
    const Intrinsics& in = v.camera.intrinsics();
    const std::filesystem::path image_name = std::filesystem::path(v.name).filename();
    const std::filesystem::path cam_file = dir / std::filesystem::path(image_name).replace_extension(".cam");
    const Eigen::Matrix3d& R = v.camera.rotation();
    const Eigen::Vector3d& t = v.camera.translation();
    const double larger = std::max(in.width, in.height);
    const double f = (in.width >= in.height ? in.fx : in.fy) / larger;
    std::ostringstream text;
    text << format_double(t.x()) << ' ' << format_double(t.y()) << ' ' << format_double(t.z());
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) text << ' ' << format_double(R(r, c));
    text << '\n'
         << format_double(f) << ' ' << format_double(in.k1) << ' ' << format_double(in.k2) << ' ' << format_double(in.fy / in.fx)
         << ' ' << format_double(in.cx / in.width) << ' ' << format_double(in.cy / in.height) << '\n';
    core::write_file_atomically(cam_file, [&](std::ostream& out) { out << text.str(); });

    const std::filesystem::path target = dir / image_name;
    std::error_code ec;
    if (std::filesystem::equivalent(v.image_path, target, ec)) continue;
    if (std::filesystem::exists(target, ec) || std::filesystem::is_symlink(target, ec)) std::filesystem::remove(target, ec);
    std::filesystem::create_symlink(std::filesystem::absolute(v.image_path), target, ec);
    if (ec) {
      std::filesystem::copy_file(v.image_path, target, std::filesystem::copy_options::overwrite_existing, ec);
      if (ec) throw SceneError("view '" + v.name + "': cannot link or copy '" + v.image_path.string() + "' into '" + dir.string() + "'");
    }
  }
}

}  // namespace utx::scene
