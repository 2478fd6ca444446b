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
#include "scene/scene.h"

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

// For the faces a result textures from no photo (filled or untextured; face_view -1 in the
// sidecar): how many some photo of the scene truly sees (in front of it and inside its frame,
// facing it, neither the truth mesh nor a car of that photo in between): faces lost by
// visibility or photo-consistency rather than hidden. {"unseen_faces", "unseen_seen_by_a_photo",
// "unseen_seen_rate"}; empty when no mesh has a sidecar.
nlohmann::json check_unseen_faces(const std::vector<TexturedMesh>& meshes, const scene::RayCaster& truth,
                                  const std::map<std::string, PhotoTruth>& photos, const std::vector<scene::View>& views);

}  // namespace utx::eval
