#include "scene/odm_project.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "scene/odm_coords.h"

namespace utx::scene {
namespace {

std::filesystem::path first_file(std::initializer_list<std::filesystem::path> candidates) {
  std::error_code ec;
  for (const std::filesystem::path& p : candidates)
    if (std::filesystem::is_regular_file(p, ec)) return p;
  return {};
}

}  // namespace

bool is_odm_project(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir / "opensfm", ec) &&
         (std::filesystem::is_directory(dir / "odm_meshing", ec) || std::filesystem::is_directory(dir / "odm_georeferencing", ec));
}

std::filesystem::path odm_camera_file(const std::filesystem::path& project) {
  return first_file({project / "opensfm" / "undistorted" / "reconstruction.nvm", project / "opensfm" / "reconstruction.nvm"});
}

std::filesystem::path odm_mesh_file(const std::filesystem::path& project) {
  return first_file({project / "odm_meshing" / "odm_mesh.ply", project / "odm_meshing" / "odm_25dmesh.ply"});
}

std::optional<OdmGeoreference> read_odm_georeference(const std::filesystem::path& project, std::vector<std::string>& problems) {
  const std::filesystem::path file = first_file({project / "odm_georeferencing" / "coords.txt",
                                                 project / "odm_georeferencing" / "odm_georeferencing_model_geo.txt"});
  if (file.empty()) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  const std::optional<UtmPosition> utm = parse_odm_coords(text.str(), file.string(), problems);
  if (!utm) return std::nullopt;
  const GeodeticPosition g = utm_to_geodetic(*utm);
  OdmGeoreference out;
  out.origin = Georeference{g.lat, g.lon, 0.0};
  std::ostringstream note;
  note << std::fixed << std::setprecision(2) << "ODM's frame is the UTM zone " << utm->zone << (utm->north ? 'N' : 'S')
       << " grid, placed as east-north-up at its offset: grid and true north differ there by " << std::abs(g.convergence)
       << " degrees, and grid distances are " << std::setprecision(5) << g.scale << " of true ones";
  out.note = note.str();
  return out;
}

}  // namespace utx::scene
