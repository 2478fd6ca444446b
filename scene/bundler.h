#pragma once
// Bundler's bundle.out (v0.3) and its image list:
//   # Bundle file v0.3
//   <num_cameras> <num_points>
//   per camera:  f k1 k2  /  R (three lines of three)  /  t        (then the points, not read)
// and the list file, one line per camera: the image path, optionally followed by "0 <focal>".
// Bundler's camera looks down -z with +y up: P = R X + t, p = -P / P.z, pixel offset from the
// image centre f r(p) p with x right and y up, r(p) = 1 + k1 |p|^2 + k2 |p|^4. In utexgen's frame
// (x right, y down, z forward) that is R' = diag(1, -1, -1) R, t' = diag(1, -1, -1) t, and the
// same radial polynomial on normalised coordinates (COLMAP's RADIAL), principal point at the
// image centre. A camera with f = 0 was not registered and is skipped. docs/scene-format.md.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace utx::scene {

struct BundlerCamera {
  std::string name;            // the list file's path of the image (relative to the list's folder)
  double focal = 0;            // pixels
  double k1 = 0, k2 = 0;       // on normalised coordinates
  Eigen::Matrix3d rotation;    // world -> camera, utexgen's frame (converted from Bundler's)
  Eigen::Vector3d translation; // world -> camera, utexgen's frame
  std::size_t line = 0;        // of the camera's first line in the bundle file
};

// Appends a problem naming the file and line for every malformed entry: a wrong header, counts
// that are missing or larger than the file, a camera line that is not three numbers, a rotation
// that is not orthonormal with determinant +1, a negative focal length, a truncated file, a list
// whose number of images differs from the number of cameras, a list line without a path, a
// repeated image. Returns the registered cameras (f > 0) that are usable.
std::vector<BundlerCamera> parse_bundler(std::string_view bundle, const std::string& bundle_file, std::string_view list,
                                         const std::string& list_file, std::vector<std::string>& problems);

}  // namespace utx::scene
