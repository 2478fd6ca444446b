#include "scene/colmap.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include <Eigen/Geometry>

#include "core/atomic_file.h"
#include "core/input_file.h"

namespace utx::scene {
namespace {

struct CameraRecord {
  Intrinsics intrinsics;
  std::string where;  // for messages
};

struct ImageRecord {
  std::uint32_t camera_id = 0;
  Eigen::Quaterniond q;
  Eigen::Vector3d t;
  std::string name;
  std::string where;
};

std::string at_line(const std::string& file, std::size_t line) {
  return file + ":" + std::to_string(line);
}

// COLMAP parameter order per model: f cx cy | fx fy cx cy | f cx cy k | f cx cy k1 k2 |
// fx fy cx cy k1 k2 p1 p2.
Intrinsics intrinsics_from_params(CameraModel model, int width, int height, const std::vector<double>& p) {
  Intrinsics in;
  in.model = model;
  in.width = width;
  in.height = height;
  switch (model) {
    case CameraModel::SimplePinhole: in.fx = in.fy = p[0]; in.cx = p[1]; in.cy = p[2]; break;
    case CameraModel::Pinhole: in.fx = p[0]; in.fy = p[1]; in.cx = p[2]; in.cy = p[3]; break;
    case CameraModel::SimpleRadial: in.fx = in.fy = p[0]; in.cx = p[1]; in.cy = p[2]; in.k1 = p[3]; break;
    case CameraModel::Radial: in.fx = in.fy = p[0]; in.cx = p[1]; in.cy = p[2]; in.k1 = p[3]; in.k2 = p[4]; break;
    case CameraModel::OpenCV:
      in.fx = p[0]; in.fy = p[1]; in.cx = p[2]; in.cy = p[3]; in.k1 = p[4]; in.k2 = p[5]; in.p1 = p[6]; in.p2 = p[7];
      break;
  }
  return in;
}

std::vector<double> params_of(const Intrinsics& in) {
  switch (in.model) {
    case CameraModel::SimplePinhole: return {in.fx, in.cx, in.cy};
    case CameraModel::Pinhole: return {in.fx, in.fy, in.cx, in.cy};
    case CameraModel::SimpleRadial: return {in.fx, in.cx, in.cy, in.k1};
    case CameraModel::Radial: return {in.fx, in.cx, in.cy, in.k1, in.k2};
    case CameraModel::OpenCV: return {in.fx, in.fy, in.cx, in.cy, in.k1, in.k2, in.p1, in.p2};
  }
  return {};
}

void check_intrinsics(const Intrinsics& in, const std::string& where, std::vector<std::string>& problems) {
  if (!(in.fx > 0) || !(in.fy > 0) || !std::isfinite(in.fx) || !std::isfinite(in.fy))
    problems.push_back(where + ": focal length must be positive, got " + std::to_string(in.fx) +
                       (in.fx != in.fy ? " / " + std::to_string(in.fy) : ""));
  const std::vector<double> params = params_of(in);
  if (!std::all_of(params.begin(), params.end(), [](double p) { return std::isfinite(p); }))
    problems.push_back(where + ": every camera parameter must be a finite number");
  if (in.width <= 0 || in.height <= 0)
    problems.push_back(where + ": image size must be positive, got " + std::to_string(in.width) + "x" + std::to_string(in.height));
}

bool is_blank_or_comment(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

// COLMAP image sizes are 64-bit in its files; ours are int.
bool valid_image_size(long long width, long long height) {
  return width > 0 && height > 0 && width <= std::numeric_limits<int>::max() && height <= std::numeric_limits<int>::max();
}

void read_cameras_text(std::istream& in, const std::string& file, std::map<std::uint32_t, CameraRecord>& cameras,
                       std::vector<std::string>& problems) {
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (is_blank_or_comment(line)) continue;
    const std::string where = at_line(file, number);
    std::istringstream words(line);
    long long id = -1;
    std::string model_name;
    long long width = 0, height = 0;
    if (!(words >> id >> model_name >> width >> height) || id < 0 || id > UINT32_MAX) {
      problems.push_back(where + ": expected 'CAMERA_ID MODEL WIDTH HEIGHT PARAMS...', got '" + line + "'");
      continue;
    }
    CameraModel model;
    if (!camera_model_from_string(model_name, model)) {
      problems.push_back(where + ": camera " + std::to_string(id) + " has unsupported model '" + model_name +
                         "' (supported: SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV)");
      continue;
    }
    if (!valid_image_size(width, height)) {
      problems.push_back(where + ": camera " + std::to_string(id) + " has image size " + std::to_string(width) + "x" +
                         std::to_string(height) + " (each side must be between 1 and " +
                         std::to_string(std::numeric_limits<int>::max()) + ")");
      continue;
    }
    std::vector<double> params;
    std::string token;
    bool bad = false;
    while (words >> token) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end != token.c_str() + token.size()) bad = true;
      params.push_back(v);
    }
    if (bad || params.size() != colmap_param_count(model)) {
      problems.push_back(where + ": camera " + std::to_string(id) + " (" + model_name + ") needs " +
                         std::to_string(colmap_param_count(model)) + " numeric parameters, got '" + line + "'");
      continue;
    }
    CameraRecord record{intrinsics_from_params(model, static_cast<int>(width), static_cast<int>(height), params),
                        where + " (camera " + std::to_string(id) + ")"};
    check_intrinsics(record.intrinsics, record.where, problems);
    if (!cameras.emplace(static_cast<std::uint32_t>(id), record).second)
      problems.push_back(where + ": camera id " + std::to_string(id) + " appears twice");
  }
}

// NAME is the last field of an image line and runs to its end: COLMAP writes a name as it is, spaces
// included. Only the white space around it is dropped (a CR of a file written on Windows).
std::string name_at_end(std::istream& words) {
  std::string rest;
  std::getline(words >> std::ws, rest);
  const auto last = rest.find_last_not_of(" \t\r");
  return last == std::string::npos ? std::string() : rest.substr(0, last + 1);
}

void read_images_text(std::istream& in, const std::string& file, std::vector<ImageRecord>& images,
                      std::vector<std::string>& problems) {
  std::string line, points;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (is_blank_or_comment(line)) continue;
    const std::string where = at_line(file, number);
    // Every image line is followed by its POINTS2D line, which may be empty.
    if (std::getline(in, points)) ++number;
    std::istringstream words(line);
    long long image_id = -1, camera_id = -1;
    double qw, qx, qy, qz, tx, ty, tz;
    ImageRecord record;
    if (words >> image_id >> qw >> qx >> qy >> qz >> tx >> ty >> tz >> camera_id) record.name = name_at_end(words);
    if (!words || record.name.empty() || camera_id < 0 || camera_id > UINT32_MAX) {
      problems.push_back(where + ": expected 'IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME', got '" + line + "'");
      continue;
    }
    record.camera_id = static_cast<std::uint32_t>(camera_id);
    record.q = Eigen::Quaterniond(qw, qx, qy, qz);
    record.t = Eigen::Vector3d(tx, ty, tz);
    record.where = where + " (image '" + record.name + "')";
    images.push_back(std::move(record));
  }
}

class BinaryFile {
 public:
  BinaryFile(std::istream& in, const std::string& name) : name_(name), in_(in) {}
  template <typename T>
  bool read(T& value, const std::string& what, std::vector<std::string>& problems) {
    if (in_.read(reinterpret_cast<char*>(&value), sizeof(T))) return true;
    problems.push_back(name_ + ": file is truncated while reading " + what);
    return false;
  }
  bool read_string(std::string& out, const std::string& what, std::vector<std::string>& problems) {
    out.clear();
    char c;
    while (in_.get(c)) {
      if (c == '\0') return true;
      out.push_back(c);
    }
    problems.push_back(name_ + ": file is truncated while reading " + what);
    return false;
  }
  // A count read from the file, checked against the bytes left before anything is sized by it.
  bool count_fits(std::uint64_t count, std::uint64_t min_item_bytes, const std::string& what,
                  std::vector<std::string>& problems) {
    const std::uint64_t left = remaining();
    if (count <= left / min_item_bytes) return true;
    problems.push_back(name_ + ": the file declares " + std::to_string(count) + " " + what + " of at least " +
                       std::to_string(min_item_bytes) + " bytes each, but only " + std::to_string(left) +
                       " bytes follow the count");
    return false;
  }
  const std::string& name() const { return name_; }
  void skip(std::uint64_t bytes) { in_.seekg(static_cast<std::streamoff>(bytes), std::ios::cur); }
  std::uint64_t remaining() {
    const auto here = in_.tellg();
    in_.seekg(0, std::ios::end);
    const auto end = in_.tellg();
    in_.seekg(here);
    return static_cast<std::uint64_t>(end - here);
  }

 private:
  std::string name_;
  std::istream& in_;
};

std::optional<CameraModel> model_from_id(int id) {
  for (CameraModel m : {CameraModel::SimplePinhole, CameraModel::Pinhole, CameraModel::SimpleRadial, CameraModel::Radial,
                        CameraModel::OpenCV})
    if (colmap_model_id(m) == id) return m;
  return std::nullopt;
}

// The smallest record each binary file can hold: a camera with the fewest parameters (3), an image
// with an empty name and no 2D points.
constexpr std::uint64_t kMinCameraBytes = 4 + 4 + 8 + 8 + 3 * 8;
constexpr std::uint64_t kMinImageBytes = 4 + 7 * 8 + 4 + 1 + 8;

void read_cameras_binary(std::istream& stream, const std::string& file, std::map<std::uint32_t, CameraRecord>& cameras,
                         std::vector<std::string>& problems) {
  BinaryFile in(stream, file);
  std::uint64_t count = 0;
  if (!in.read(count, "the camera count", problems)) return;
  if (!in.count_fits(count, kMinCameraBytes, "cameras", problems)) return;
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::string what = "camera " + std::to_string(i + 1) + " of " + std::to_string(count);
    std::uint32_t id = 0;
    std::int32_t model_id = 0;
    std::uint64_t width = 0, height = 0;
    if (!in.read(id, what, problems) || !in.read(model_id, what, problems) || !in.read(width, what, problems) ||
        !in.read(height, what, problems))
      return;
    const std::string where = file + " (camera " + std::to_string(id) + ")";
    const auto model = model_from_id(model_id);
    if (!model) {
      problems.push_back(where + ": unsupported model id " + std::to_string(model_id));
      return;  // the parameter count is unknown, so the rest of the file cannot be parsed
    }
    std::vector<double> params(colmap_param_count(*model));
    for (double& p : params)
      if (!in.read(p, what, problems)) return;
    if (width > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) ||
        height > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) || width == 0 || height == 0) {
      problems.push_back(where + ": image size " + std::to_string(width) + "x" + std::to_string(height) +
                         " (each side must be between 1 and " + std::to_string(std::numeric_limits<int>::max()) + ")");
      continue;
    }
    CameraRecord record{intrinsics_from_params(*model, static_cast<int>(width), static_cast<int>(height), params), where};
    check_intrinsics(record.intrinsics, where, problems);
    if (!cameras.emplace(id, record).second) problems.push_back(where + ": camera id appears twice");
  }
}

void read_images_binary(std::istream& stream, const std::string& file, std::vector<ImageRecord>& images,
                        std::vector<std::string>& problems) {
  BinaryFile in(stream, file);
  std::uint64_t count = 0;
  if (!in.read(count, "the image count", problems)) return;
  if (!in.count_fits(count, kMinImageBytes, "images", problems)) return;
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::string what = "image " + std::to_string(i + 1) + " of " + std::to_string(count);
    std::uint32_t image_id = 0;
    double v[7];
    ImageRecord record;
    if (!in.read(image_id, what, problems)) return;
    for (double& x : v)
      if (!in.read(x, what, problems)) return;
    if (!in.read(record.camera_id, what, problems) || !in.read_string(record.name, what, problems)) return;
    std::uint64_t num_points = 0;
    if (!in.read(num_points, what, problems)) return;
    constexpr std::uint64_t kPointBytes = 2 * sizeof(double) + sizeof(std::uint64_t);
    if (num_points > in.remaining() / kPointBytes) {
      problems.push_back(file + ": the file declares " + std::to_string(num_points) + " 2D points for " + what +
                         " but is truncated before their end");
      return;
    }
    in.skip(num_points * kPointBytes);
    record.q = Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
    record.t = Eigen::Vector3d(v[4], v[5], v[6]);
    record.where = file + " (image '" + record.name + "')";
    images.push_back(std::move(record));
  }
}

std::string format_double(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

struct NumberedModel {
  std::vector<Intrinsics> cameras;   // camera id = index + 1
  std::vector<std::uint32_t> camera_of_view;
};

bool same_intrinsics(const Intrinsics& a, const Intrinsics& b) {
  return a.model == b.model && a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx &&
         a.cy == b.cy && a.k1 == b.k1 && a.k2 == b.k2 && a.p1 == b.p1 && a.p2 == b.p2;
}

NumberedModel number_cameras(const std::vector<View>& views) {
  NumberedModel m;
  for (const View& v : views) {
    const Intrinsics& in = v.camera.intrinsics();
    std::uint32_t id = 0;
    for (std::size_t c = 0; c < m.cameras.size(); ++c)
      if (same_intrinsics(m.cameras[c], in)) id = static_cast<std::uint32_t>(c + 1);
    if (id == 0) {
      m.cameras.push_back(in);
      id = static_cast<std::uint32_t>(m.cameras.size());
    }
    m.camera_of_view.push_back(id);
  }
  return m;
}

Eigen::Quaterniond quaternion_of(const Camera& camera) {
  Eigen::Quaterniond q(camera.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;  // one canonical sign, so round trips compare equal
  return q;
}

template <typename T>
void put(std::ostream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

}  // namespace

int colmap_model_id(CameraModel model) {
  switch (model) {
    case CameraModel::SimplePinhole: return 0;
    case CameraModel::Pinhole: return 1;
    case CameraModel::SimpleRadial: return 2;
    case CameraModel::Radial: return 3;
    case CameraModel::OpenCV: return 4;
  }
  return -1;
}

std::size_t colmap_param_count(CameraModel model) {
  switch (model) {
    case CameraModel::SimplePinhole: return 3;
    case CameraModel::Pinhole: return 4;
    case CameraModel::SimpleRadial: return 4;
    case CameraModel::Radial: return 5;
    case CameraModel::OpenCV: return 8;
  }
  return 0;
}

bool is_colmap_model_dir(const std::filesystem::path& dir) {
  return (std::filesystem::exists(dir / "cameras.txt") && std::filesystem::exists(dir / "images.txt")) ||
         (std::filesystem::exists(dir / "cameras.bin") && std::filesystem::exists(dir / "images.bin"));
}

std::vector<View> read_colmap_model(const std::filesystem::path& model_dir, const std::filesystem::path& images_dir,
                                    std::vector<std::string>& problems) {
  const auto has_pair = [&](const char* extension) {
    // A path that cannot be examined counts as present: its check below says why.
    const auto present = [&](const char* stem) {
      std::error_code ec;
      const auto status = std::filesystem::symlink_status(model_dir / (stem + std::string(extension)), ec);
      return status.type() != std::filesystem::file_type::not_found;
    };
    return present("cameras") && present("images");
  };
  const bool text = has_pair(".txt");
  if (!text && !has_pair(".bin")) {
    problems.push_back(model_dir.string() + ": no COLMAP model (cameras.txt + images.txt or cameras.bin + images.bin)");
    return {};
  }
  const ColmapEncoding encoding = text ? ColmapEncoding::Text : ColmapEncoding::Binary;
  const std::string extension = text ? ".txt" : ".bin";
  const std::filesystem::path cameras_file = model_dir / ("cameras" + extension);
  const std::filesystem::path images_file = model_dir / ("images" + extension);
  bool readable = true;
  for (const std::filesystem::path& file : {cameras_file, images_file})
    if (const std::string problem = core::input_file_problem(file); !problem.empty()) {
      problems.push_back(file.string() + ": " + problem);
      readable = false;
    }
  if (!readable) return {};
  std::ifstream cameras(cameras_file, std::ios::binary);
  std::ifstream images(images_file, std::ios::binary);
  if (!cameras) problems.push_back(cameras_file.string() + ": cannot open");
  if (!images) problems.push_back(images_file.string() + ": cannot open");
  if (!cameras || !images) return {};
  return read_colmap_streams(encoding, cameras, cameras_file.string(), images, images_file.string(), images_dir, problems);
}

std::vector<View> read_colmap_streams(ColmapEncoding encoding, std::istream& cameras_in, const std::string& cameras_name,
                                      std::istream& images_in, const std::string& images_name,
                                      const std::filesystem::path& images_dir, std::vector<std::string>& problems) {
  std::map<std::uint32_t, CameraRecord> cameras;
  std::vector<ImageRecord> images;
  if (encoding == ColmapEncoding::Text) {
    read_cameras_text(cameras_in, cameras_name, cameras, problems);
    read_images_text(images_in, images_name, images, problems);
  } else {
    read_cameras_binary(cameras_in, cameras_name, cameras, problems);
    read_images_binary(images_in, images_name, images, problems);
  }
  std::vector<View> views;
  std::map<std::string, std::string> seen_names;
  for (const ImageRecord& image : images) {
    const auto camera = cameras.find(image.camera_id);
    if (camera == cameras.end()) {
      problems.push_back(image.where + ": unknown camera id " + std::to_string(image.camera_id));
      continue;
    }
    const double norm = image.q.norm();
    if (!(norm > 1e-12) || !std::isfinite(norm) || !image.t.allFinite()) {
      problems.push_back(image.where + ": pose has a zero or non-finite quaternion or translation");
      continue;
    }
    if (!seen_names.emplace(image.name, image.where).second) {
      problems.push_back(image.where + ": image name appears twice");
      continue;
    }
    View view;
    view.name = image.name;
    view.image_path = images_dir / image.name;
    view.camera = Camera(camera->second.intrinsics, image.q.normalized().toRotationMatrix(), image.t);
    views.push_back(std::move(view));
  }
  std::sort(views.begin(), views.end(), [](const View& a, const View& b) { return a.name < b.name; });
  return views;
}

std::vector<View> read_colmap_model(const std::filesystem::path& model_dir, const std::filesystem::path& images_dir) {
  std::vector<std::string> problems;
  std::vector<View> views = read_colmap_model(model_dir, images_dir, problems);
  if (!problems.empty()) {
    std::string message = "COLMAP model '" + model_dir.string() + "' has " + std::to_string(problems.size()) + " problem(s):";
    for (const std::string& p : problems) message += "\n  " + p;
    throw SceneError(message);
  }
  return views;
}

void write_colmap_text(const std::vector<View>& views, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const NumberedModel m = number_cameras(views);
  core::write_file_atomically(dir / "cameras.txt", [&](std::ostream& out) {
    out << "# Camera list with one line of data per camera:\n#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n";
    out << "# Number of cameras: " << m.cameras.size() << "\n";
    for (std::size_t c = 0; c < m.cameras.size(); ++c) {
      const Intrinsics& in = m.cameras[c];
      out << c + 1 << ' ' << to_string(in.model) << ' ' << in.width << ' ' << in.height;
      for (double p : params_of(in)) out << ' ' << format_double(p);
      out << '\n';
    }
  });
  core::write_file_atomically(dir / "images.txt", [&](std::ostream& out) {
    out << "# Image list with two lines of data per image:\n";
    out << "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n#   POINTS2D[] as (X, Y, POINT3D_ID)\n";
    out << "# Number of images: " << views.size() << "\n";
    for (std::size_t i = 0; i < views.size(); ++i) {
      const Eigen::Quaterniond q = quaternion_of(views[i].camera);
      const Eigen::Vector3d& t = views[i].camera.translation();
      out << i + 1 << ' ' << format_double(q.w()) << ' ' << format_double(q.x()) << ' ' << format_double(q.y()) << ' '
          << format_double(q.z()) << ' ' << format_double(t.x()) << ' ' << format_double(t.y()) << ' ' << format_double(t.z())
          << ' ' << m.camera_of_view[i] << ' ' << views[i].name << "\n\n";
    }
  });
}

void write_colmap_binary(const std::vector<View>& views, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const NumberedModel m = number_cameras(views);
  core::write_file_atomically(dir / "cameras.bin", [&](std::ostream& out) {
    put<std::uint64_t>(out, m.cameras.size());
    for (std::size_t c = 0; c < m.cameras.size(); ++c) {
      const Intrinsics& in = m.cameras[c];
      put<std::uint32_t>(out, static_cast<std::uint32_t>(c + 1));
      put<std::int32_t>(out, colmap_model_id(in.model));
      put<std::uint64_t>(out, static_cast<std::uint64_t>(in.width));
      put<std::uint64_t>(out, static_cast<std::uint64_t>(in.height));
      for (double p : params_of(in)) put<double>(out, p);
    }
  });
  core::write_file_atomically(dir / "images.bin", [&](std::ostream& out) {
    put<std::uint64_t>(out, views.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
      const Eigen::Quaterniond q = quaternion_of(views[i].camera);
      const Eigen::Vector3d& t = views[i].camera.translation();
      put<std::uint32_t>(out, static_cast<std::uint32_t>(i + 1));
      for (double v : {q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z()}) put<double>(out, v);
      put<std::uint32_t>(out, m.camera_of_view[i]);
      out.write(views[i].name.c_str(), static_cast<std::streamsize>(views[i].name.size() + 1));
      put<std::uint64_t>(out, 0);
    }
  });
}

}  // namespace utx::scene
