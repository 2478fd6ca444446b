#pragma once
// An OpenDroneMap project folder as a scene: the cameras ODM hands MVS-Texturing
// (opensfm/undistorted/reconstruction.nvm, else opensfm/reconstruction.nvm), the mesh it textures
// (odm_meshing/odm_mesh.ply, else odm_meshing/odm_25dmesh.ply) and its georeference
// (odm_georeferencing/coords.txt, else odm_georeferencing/odm_georeferencing_model_geo.txt).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scene/georeference.h"

namespace utx::scene {

// A folder holding opensfm/ and at least one of odm_meshing/ and odm_georeferencing/.
bool is_odm_project(const std::filesystem::path& dir);

// Empty when the project has none.
std::filesystem::path odm_camera_file(const std::filesystem::path& project);
std::filesystem::path odm_mesh_file(const std::filesystem::path& project);

struct OdmGeoreference {
  Georeference origin;   // of ODM's local frame: the UTM offset, at height 0
  std::string note;      // how far the UTM grid is from east-north-up there, for the user
};

// Absent when the project has no georeference file (a project without GPS); a file that is there
// but malformed is a problem.
std::optional<OdmGeoreference> read_odm_georeference(const std::filesystem::path& project, std::vector<std::string>& problems);

}  // namespace utx::scene
