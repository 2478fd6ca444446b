#include "scene/nvm.h"

#include <set>

#include <Eigen/Geometry>

#include "scene/text_lines.h"

namespace utx::scene {

std::vector<NvmCamera> parse_nvm(std::string_view text, const std::string& file, std::vector<std::string>& problems) {
  TextLines lines(text);
  std::string_view line;
  const auto at = [&](std::size_t number) { return file + ":" + std::to_string(number); };
  if (!lines.next_nonblank(line)) {
    problems.push_back(file + ": empty file (expected the header 'NVM_V3')");
    return {};
  }
  const std::vector<std::string_view> header = split_words(line);
  if (header.empty() || header[0] != "NVM_V3") {
    problems.push_back(at(lines.line_number()) + ": expected the header 'NVM_V3', got " + quote_line(line));
    return {};
  }
  if (header.size() > 1) {
    // "NVM_V3 FixedK fx cx fy cy" shares one calibration whose principal point convention is
    // not documented well enough to take it over exactly.
    problems.push_back(at(lines.line_number()) + ": header options " + quote_line(line.substr(line.find_first_not_of(" \t", line.find("NVM_V3") + 6))) +
                       " are not supported (only a plain 'NVM_V3' header: per-camera focal length, principal point at the "
                       "image centre)");
    return {};
  }
  if (!lines.next_nonblank(line)) {
    problems.push_back(file + ": the file ends before the number of cameras");
    return {};
  }
  const std::vector<std::string_view> count_words = split_words(line);
  std::size_t count = 0;
  if (count_words.size() != 1 || !parse_count(count_words[0], count)) {
    problems.push_back(at(lines.line_number()) + ": expected the number of cameras, got " + quote_line(line));
    return {};
  }
  const std::size_t count_line = lines.line_number();
  // Every camera line holds at least a name and ten numbers of one character, blank-separated.
  if (count > text.size() / 22) {
    problems.push_back(at(lines.line_number()) + ": declares " + std::to_string(count) +
                       " cameras, more than the file could hold (" + std::to_string(text.size()) + " bytes)");
    return {};
  }
  std::vector<NvmCamera> cameras;
  std::set<std::string> names;
  for (std::size_t i = 0; i < count; ++i) {
    if (!lines.next_nonblank(line)) {
      problems.push_back(at(count_line) + ": declares " + std::to_string(count) + " cameras, but the file ends after " +
                         std::to_string(i) + " of them (truncated?)");
      return cameras;
    }
    const std::string where = at(lines.line_number());
    const std::vector<std::string_view> words = split_words(line);
    double v[10];
    bool numeric = words.size() == 11;
    for (std::size_t k = 0; numeric && k < 10; ++k) numeric = parse_finite(words[k + 1], v[k]);
    if (!numeric) {
      problems.push_back(where + ": camera " + std::to_string(i + 1) + " of " + std::to_string(count) +
                         ": expected '<file name> <focal> <qw qx qy qz> <cx cy cz> <radial distortion> 0', got " + quote_line(line));
      continue;
    }
    NvmCamera camera;
    camera.name = std::string(words[0]);
    camera.line = lines.line_number();
    const std::string what = where + ": camera '" + camera.name + "'";
    bool ok = true;
    if (!(v[0] > 0)) {
      problems.push_back(what + ": focal length must be positive, got " + std::string(words[1]));
      ok = false;
    }
    const Eigen::Quaterniond q(v[1], v[2], v[3], v[4]);
    if (!(q.norm() > 1e-12)) {
      problems.push_back(what + ": the quaternion is zero");
      ok = false;
    }
    if (v[8] != 0) {
      problems.push_back(what + ": radial distortion " + std::string(words[9]) +
                         " is not supported (NVM applies it to the measured point, which no camera model of utexgen "
                         "expresses); undistort the photos and export the NVM again (ODM: opensfm/undistorted/"
                         "reconstruction.nvm; COLMAP: image_undistorter)");
      ok = false;
    }
    if (!names.insert(camera.name).second) {
      problems.push_back(what + ": the file name appears twice");
      ok = false;
    }
    if (!ok) continue;
    camera.focal = v[0];
    camera.rotation = q.normalized().toRotationMatrix();
    camera.center = Eigen::Vector3d(v[5], v[6], v[7]);
    cameras.push_back(std::move(camera));
  }
  // The point count follows the cameras: anything else means the count and the lines disagree.
  if (lines.next_nonblank(line)) {
    const std::vector<std::string_view> words = split_words(line);
    std::size_t points = 0;
    if (words.empty() || !parse_count(words[0], points) || words.size() != 1)
      problems.push_back(at(lines.line_number()) + ": expected the number of points after the " + std::to_string(count) +
                         " cameras the file declares, got " + quote_line(line) + " (does the camera count match the camera lines?)");
  }
  return cameras;
}

}  // namespace utx::scene
