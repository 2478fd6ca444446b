#pragma once
// OpenDroneMap's georeference, odm_georeferencing/coords.txt (odm_georeferencing_model_geo.txt in
// older projects):
//   WGS84 UTM 32N
//   <easting offset> <northing offset>
// ODM's meshes and reconstructions are in that UTM zone's grid minus the offset, with z the
// altitude; further lines (older projects list GPS positions) are not read.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/utm.h"

namespace utx::scene {

// The offset as a UTM position; appends a problem naming the file and line when the first two
// lines are not a WGS84 UTM zone (1..60, N or S) and two numbers.
std::optional<UtmPosition> parse_odm_coords(std::string_view text, const std::string& file, std::vector<std::string>& problems);

}  // namespace utx::scene
