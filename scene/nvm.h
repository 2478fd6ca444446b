#pragma once
// VisualSFM's NVM_V3 file (also written by COLMAP, OpenSfM and OpenDroneMap):
//   NVM_V3
//   <number of cameras>
//   <file name> <focal length> <qw qx qy qz> <camera centre x y z> <radial distortion> 0   (one a line)
//   <number of points> <points...>                                       (not read)
// The quaternion is the world-to-camera rotation, in COLMAP's camera frame (x right, y down, z
// forward); the centre is the camera's position in the world, not a translation; the focal length
// is in pixels and the principal point is the image centre (NVM has none). Only the first model of
// the file is read. See docs/scene-format.md.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace utx::scene {

struct NvmCamera {
  std::string name;              // as written; relative paths are relative to the file's folder
  double focal = 0;              // pixels
  Eigen::Matrix3d rotation;      // world -> camera
  Eigen::Vector3d center;        // in the world
  std::size_t line = 0;          // of the camera in the file, for messages
};

// Appends a problem naming `file` and the line for every malformed or unsupported entry: a wrong
// header, a missing or non-integer count, a camera line that is not a name and ten numbers, a
// non-positive focal length, a zero quaternion, a nonzero radial distortion (refused: NVM applies
// it to the measured point, which no camera model of utexgen expresses), a repeated name, fewer
// camera lines than the count. Returns the cameras that are usable.
std::vector<NvmCamera> parse_nvm(std::string_view text, const std::string& file, std::vector<std::string>& problems);

}  // namespace utx::scene
