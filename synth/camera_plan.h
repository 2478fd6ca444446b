#pragma once
// Where the photos and the held-out evaluation cameras are: a drone survey's nadir grid (80%
// forward, ~70% side overlap) plus oblique photos in four directions; evaluation cameras nadir
// over every interior tile border and corner, and obliques looking across each border.

#include <string>
#include <vector>

#include "scene/camera.h"
#include "synth/world.h"

namespace utx::synth {

struct PlannedCamera {
  std::string name;  // image file name, e.g. "photo_0003.png"
  std::string kind;  // "nadir", "oblique_+x", "border_nadir", "corner_nadir", "border_oblique"
  scene::Camera camera;
};

// Metres per pixel of the nadir photos on flat ground at terrain height zero.
double nadir_photo_gsd(const World& world);

std::vector<PlannedCamera> plan_photos(const World& world);
std::vector<PlannedCamera> plan_eval_cameras(const World& world);

// Camera at `centre` looking at `target`; `image_up` is the world direction shown upwards.
scene::Camera look_at(const scene::Intrinsics& intrinsics, const Eigen::Vector3d& centre, const Eigen::Vector3d& target,
                      const Eigen::Vector3d& image_up);
scene::Intrinsics pinhole(int width, int height, double horizontal_fov_deg);

}  // namespace utx::synth
