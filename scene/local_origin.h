#pragma once
// The scene's local origin: meshes are held as 32-bit floats, which are 0.25-0.5 m apart at the
// 4,000 km of a UTM northing or an Earth-centred coordinate. load_scene therefore moves the whole
// scene (cameras, tile boxes, and every mesh as it is read) to a local frame whose origin, kept in
// double, is subtracted before anything becomes a float; outputs add it back (docs/scene-format.md).
//
// The origin depends only on the union of the tile boxes in tiles.json, so every tile and every
// process (tiles run independently, possibly on other machines) picks the same one:
// - (0, 0, 0) while that box lies within kLocalFrameReach of 0 on every axis (float spacing there
//   is at most 0.25 mm), so scenes given in a local frame are computed exactly as given;
// - otherwise the box centre rounded to a whole multiple of kLocalOriginStep on each axis, so
//   that small edits of the tiles (one more tile at the edge) do not move the frame, and with it
//   every cached product.

#include <Eigen/Core>

#include "scene/mesh.h"

namespace utx::scene {

inline constexpr double kLocalFrameReach = 2048.0;  // metres
inline constexpr double kLocalOriginStep = 100.0;   // metres

Eigen::Vector3d choose_local_origin(const Box3& scene_box);

}  // namespace utx::scene
