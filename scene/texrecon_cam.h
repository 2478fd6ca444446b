#pragma once
// MVS-Texturing's camera folder: an image `name.ext` with a `name.cam` beside it.
//   line 1: tx ty tz r00 r01 r02 r10 r11 r12 r20 r21 r22   (world-to-camera, row-major R)
//   line 2: f d0 d1 paspect ppx ppy
// f is the focal length divided by the larger image side; paspect = fy / fx; (ppx, ppy) is the
// principal point divided by width and height, measured from the top-left corner of pixel (0, 0)
// (COLMAP's continuous convention, so cx = ppx * width exactly). d0, d1 are radial coefficients
// on normalised (focal-divided) coordinates and map to k1, k2: RADIAL when paspect is 1, OPENCV
// (p1 = p2 = 0) otherwise; no distortion gives PINHOLE. See docs/scene-format.md.

#include <filesystem>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace utx::scene {

// Every image (jpg, jpeg, png, tif, tiff, exr) with a .cam beside it, sorted by name; the image
// size is read from the image file. Throws SceneError listing every malformed line, non-positive
// focal length, non-orthonormal rotation and unreadable image.
std::vector<View> read_cam_folder(const std::filesystem::path& dir);
std::vector<View> read_cam_folder(const std::filesystem::path& dir, std::vector<std::string>& problems);

// Writes `<stem>.cam` for every view into `dir` and, when the image is not already there, a
// symbolic link to it (a copy where links are not possible), so `dir` is a complete texrecon
// input. Throws SceneError for cameras .cam cannot express (tangential distortion). Atomic per file.
void write_cam_folder(const std::vector<View>& views, const std::filesystem::path& dir);

}  // namespace utx::scene
