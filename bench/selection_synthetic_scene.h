#pragma once
// A synthetic view-selection scene with ground truth: a flat textured ground seen by a grid of
// nadir cameras, some photos out of focus, and in every photo a few moving objects (striped discs,
// high gradient, so a sharpness-seeking data term is drawn to them) at places where no other photo
// shows them. Visibility is exact (a plane occludes nothing), so the candidates are built directly.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "nodes/common/candidates.h"
#include "nodes/common/run_inputs.h"

namespace utx::bench {

struct SyntheticSceneSpec {
  int grid_squares = 60;   // ground mesh: grid_squares^2 squares, two faces each
  int cameras_per_side = 4;
  int image_width = 320, image_height = 240;
  int occluders_per_photo = 4;
  double occluder_radius = 3.0;  // metres; the ground is 100 m wide
  std::uint32_t seed = 1;
};

struct SyntheticScene {
  nodes::SceneContext scene;
  nodes::TileInput tile;
  nodes::Candidates candidates;
  // Per Candidates entry: 1 when a moving object covers the face's centroid in that photo.
  std::vector<std::uint8_t> occluded;
};

// Photos go into `dir` (PNG, sRGB 8 bit).
SyntheticScene make_synthetic_scene(const SyntheticSceneSpec& spec, const std::filesystem::path& dir);

}  // namespace utx::bench
