#include "scene/bundler.h"

#include <set>

#include <Eigen/Dense>

#include "scene/text_lines.h"

namespace utx::scene {
namespace {

// The image paths of the list file, one per line (blank lines skipped); "0 f" after it is
// Bundler's focal prior and is not needed once the bundle holds the focal length.
std::vector<std::pair<std::string, std::size_t>> read_list(std::string_view text, const std::string& file,
                                                           std::vector<std::string>& problems) {
  std::vector<std::pair<std::string, std::size_t>> names;
  TextLines lines(text);
  std::string_view line;
  while (lines.next_nonblank(line)) {
    const std::vector<std::string_view> words = split_words(line);
    double prior = 0;
    if (words.size() == 2 || words.size() > 3 || (words.size() == 3 && (!parse_finite(words[1], prior) || !parse_finite(words[2], prior)))) {
      problems.push_back(file + ":" + std::to_string(lines.line_number()) + ": expected '<image path>' or '<image path> 0 <focal>', got " +
                         quote_line(line));
      names.emplace_back("", lines.line_number());
      continue;
    }
    names.emplace_back(std::string(words[0]), lines.line_number());
  }
  return names;
}

}  // namespace

std::vector<BundlerCamera> parse_bundler(std::string_view bundle, const std::string& bundle_file, std::string_view list,
                                         const std::string& list_file, std::vector<std::string>& problems) {
  TextLines lines(bundle);
  std::string_view line;
  const auto at = [&](std::size_t number) { return bundle_file + ":" + std::to_string(number); };
  if (!lines.next_nonblank(line)) {
    problems.push_back(bundle_file + ": empty file (expected the header '# Bundle file v0.3')");
    return {};
  }
  if (split_words(line) != std::vector<std::string_view>{"#", "Bundle", "file", "v0.3"}) {
    problems.push_back(at(lines.line_number()) + ": expected the header '# Bundle file v0.3', got " + quote_line(line));
    return {};
  }
  if (!lines.next_nonblank(line)) {
    problems.push_back(bundle_file + ": the file ends before '<num_cameras> <num_points>'");
    return {};
  }
  const std::size_t count_line = lines.line_number();
  std::vector<std::string_view> words = split_words(line);
  std::size_t count = 0, points = 0;
  if (words.size() != 2 || !parse_count(words[0], count) || !parse_count(words[1], points)) {
    problems.push_back(at(count_line) + ": expected '<num_cameras> <num_points>', got " + quote_line(line));
    return {};
  }
  // A camera takes five lines of at least three one-character numbers each.
  if (count > bundle.size() / 30) {
    problems.push_back(at(count_line) + ": declares " + std::to_string(count) + " cameras, more than the file could hold (" +
                       std::to_string(bundle.size()) + " bytes)");
    return {};
  }
  const auto names = read_list(list, list_file, problems);
  if (names.size() != count) {
    problems.push_back(list_file + ": lists " + std::to_string(names.size()) + " images, but " + at(count_line) + " declares " +
                       std::to_string(count) + " cameras");
    return {};
  }

  std::vector<BundlerCamera> cameras;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < count; ++i) {
    double v[15];
    std::size_t first_line = 0;
    bool ok = true;
    for (int row = 0; row < 5 && ok; ++row) {
      if (!lines.next_nonblank(line)) {
        problems.push_back(at(count_line) + ": declares " + std::to_string(count) + " cameras, but the file ends inside camera " +
                           std::to_string(i + 1) + " (truncated?)");
        return cameras;
      }
      if (row == 0) first_line = lines.line_number();
      words = split_words(line);
      ok = words.size() == 3;
      for (std::size_t k = 0; ok && k < 3; ++k) ok = parse_finite(words[k], v[3 * row + k]);
      if (!ok) {
        static const char* const kExpected[] = {"'f k1 k2'", "a row of R (three numbers)", "a row of R (three numbers)",
                                                "a row of R (three numbers)", "'tx ty tz'"};
        problems.push_back(at(lines.line_number()) + ": camera " + std::to_string(i + 1) + " (" + names[i].first + "): expected " +
                           kExpected[row] + ", got " + quote_line(line));
        // Skip the rest of the camera, so the next one is read from its own first line.
        for (int rest = row + 1; rest < 5; ++rest)
          if (!lines.next_nonblank(line)) break;
      }
    }
    if (!ok) continue;
    const std::string where = at(first_line) + ": camera " + std::to_string(i + 1) + " ('" + names[i].first + "')";
    if (v[0] == 0) continue;  // not registered by Bundler
    if (!(v[0] > 0)) {
      problems.push_back(where + ": focal length must be positive (or 0 for a camera not registered), got " + std::to_string(v[0]));
      continue;
    }
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = v[3 + 3 * r + c];
    const double orthogonality_error = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orthogonality_error > 1e-5 || R.determinant() < 0) {
      problems.push_back(where + ": rotation is not orthonormal with determinant +1 (|R R^T - I| = " + std::to_string(orthogonality_error) +
                         ", det = " + std::to_string(R.determinant()) + ")");
      continue;
    }
    if (names[i].first.empty()) continue;  // its list line is already reported
    if (!seen.insert(names[i].first).second) {
      problems.push_back(list_file + ":" + std::to_string(names[i].second) + ": image '" + names[i].first + "' appears twice");
      continue;
    }
    const Eigen::Vector3d flip(1, -1, -1);
    BundlerCamera camera;
    camera.name = names[i].first;
    camera.focal = v[0];
    camera.k1 = v[1];
    camera.k2 = v[2];
    camera.rotation = flip.asDiagonal() * R;
    camera.translation = flip.asDiagonal() * Eigen::Vector3d(v[12], v[13], v[14]);
    camera.line = first_line;
    cameras.push_back(std::move(camera));
  }
  return cameras;
}

}  // namespace utx::scene
