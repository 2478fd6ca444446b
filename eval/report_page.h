#pragma once
// The report folder: eval.json, index.html and per-camera PNGs (render, reference, heat map).

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/compare.h"

namespace utx::eval {

struct CameraImages {
  std::string name;
  ImagePair pair;
  std::array<double, 3> gain{1, 1, 1};
};

// Writes <name>_result.png, <name>_reference.png, <name>_error.png for each camera.
void write_camera_images(const std::filesystem::path& dir, const CameraImages& camera);
// eval.json and index.html (which shows the images of every camera listed in numbers["cameras"]).
void write_report(const std::filesystem::path& dir, const nlohmann::json& numbers, const std::string& reference_label);

}  // namespace utx::eval
