#pragma once
// Per-face truth checks for results that record the chosen photo per face (<id>.faces.json):
// was the face truly occluded in that photo (exact ray casting on the untiled truth mesh), and
// did a moving object cover it there.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "eval/textured_mesh.h"
#include "scene/raycaster.h"

namespace utx::eval {

struct CarBox {
  Eigen::Vector3d centre;
  double heading = 0, length = 0, width = 0, height = 0;
  // Does the segment origin -> origin + t*direction, t in (0, t_max), pass through the box?
  bool blocks(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max) const;
};

struct PhotoTruth {
  Eigen::Vector3d true_centre;
  std::vector<CarBox> cars;
};

// Photo name -> true camera centre and cars, from truth/truth.json and truth/moving_objects.json.
std::map<std::string, PhotoTruth> read_photo_truth(const std::filesystem::path& truth_dir);

// Adds {"faces_with_view", "visibility_errors", "visibility_error_rate", "occluder_faces",
// "occluder_rate"} for every mesh with a faces.json sidecar; "faces_json": false when none has one.
nlohmann::json check_faces(const std::vector<TexturedMesh>& meshes, const scene::RayCaster& truth,
                           const std::map<std::string, PhotoTruth>& photos);

}  // namespace utx::eval
