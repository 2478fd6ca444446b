#pragma once
// What identifies a view's camera to a cache, in one fixed order, so that every key that depends
// on the cameras (depth maps, SceneIndex, a tile's inputs) hashes the same fields: the view's
// name, the model's name, width and height, fx, fy, cx, cy, k1, k2, p1, p2, the rotation
// (row-major) and the translation. Each key encodes the values its own way.

#include <cstdint>
#include <string_view>

#include "scene/scene.h"

namespace utx::scene {

// `sink` is called with std::string_view (names), std::int64_t (image size) and double (the rest).
template <class Sink>
void for_each_camera_field(const View& view, Sink&& sink) {
  const Intrinsics& in = view.camera.intrinsics();
  sink(std::string_view(view.name));
  sink(std::string_view(to_string(in.model)));
  sink(static_cast<std::int64_t>(in.width));
  sink(static_cast<std::int64_t>(in.height));
  for (double v : {in.fx, in.fy, in.cx, in.cy, in.k1, in.k2, in.p1, in.p2}) sink(v);
  for (int i = 0; i < 9; ++i) sink(view.camera.rotation()(i / 3, i % 3));
  for (int i = 0; i < 3; ++i) sink(view.camera.translation()[i]);
}

}  // namespace utx::scene
