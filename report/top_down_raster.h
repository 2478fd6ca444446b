#pragma once
// Orthographic top-down pictures of tile meshes for the run report: a z-buffer rasteriser where the
// highest surface wins, shaded by a callback (flat patch colours, or texels of the baked atlas).

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "scene/mesh.h"

namespace utx::report {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<float> rgb;  // linear, row-major, top row = largest y (north up)
  void resize(int w, int h, const Eigen::Vector3f& fill);
  Eigen::Vector3f at(int x, int y) const {
    const float* p = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
    return {p[0], p[1], p[2]};
  }
};

// Maps the x/y extent of `region` onto an image whose longer side has `max_side` pixels.
struct TopDownView {
  double x0 = 0, y1 = 0;      // world x of the left edge, world y of the top edge
  double pixels_per_unit = 1;
  int width = 0, height = 0;
  static TopDownView fit(const scene::Box3& region, int max_side);
  Eigen::Vector2d to_pixel(double x, double y) const { return {(x - x0) * pixels_per_unit, (y1 - y) * pixels_per_unit}; }
};

// Colour of face `face` at barycentric (1 - b1 - b2, b1, b2).
using FaceShader = std::function<Eigen::Vector3f(std::size_t face, float b1, float b2)>;

// Draws every face into `image` (sized by `view`), keeping per pixel the highest z seen so far in
// `zbuffer`, so several meshes can be drawn into one picture.
void rasterize_top_down(const scene::TriangleMesh& mesh, const FaceShader& shade, const TopDownView& view,
                        RgbImage& image, std::vector<float>& zbuffer);

}  // namespace utx::report
