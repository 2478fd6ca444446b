#include "scene/scene_cut.h"

#include "scene/local_origin.h"
#include "scene/mesh.h"
#include "scene/scene_json.h"
#include "scene/tiles_json.h"

namespace utx::scene {

namespace fs = std::filesystem;

namespace {

std::vector<View> views_or_throw(const SceneDescription& d) {
  std::vector<std::string> problems;
  std::vector<View> views = read_views(d, problems);
  if (!problems.empty()) {
    std::string message = "cameras '" + d.cameras.string() + "' have " + std::to_string(problems.size()) + " problem(s):";
    for (const std::string& p : problems) message += "\n  " + p;
    throw SceneError(message);
  }
  return views;
}

// What the cut reads, all of it before anything is written.
struct CutInputs {
  TriangleMesh mesh;  // in the local frame around `origin`
  MeshReport report;
  // Far from 0 (UTM, ECEF) the cut works in a local frame, and the tiles are written in double.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::optional<SceneDescription> description;
  std::vector<View> views;
};

CutInputs read_cut_inputs(const CutOptions& options, CutResult& result) {
  CutInputs in;
  result.mesh = options.mesh;
  if (!options.cameras.empty()) {
    in.description = describe_scene_source(options.cameras, options.source);
    in.description->tiles.reset();
    if (result.mesh.empty() && in.description->whole_mesh) result.mesh = *in.description->whole_mesh;
    in.description->whole_mesh.reset();
    if (options.georeference) in.description->georeference = *options.georeference;
    else result.source_notes = in.description->notes;
  } else if (options.georeference) {
    throw SceneError("a georeference goes into scene.json, which only a cut with cameras writes");
  }
  if (result.mesh.empty())
    throw SceneError("no mesh to cut: name one (only an OpenDroneMap project as the camera source brings its own)");
  in.mesh = load_mesh(result.mesh, &in.report);
  in.origin = choose_local_origin(in.mesh.bounds());
  if (!in.origin.isZero(0)) in.mesh = load_mesh(result.mesh, in.origin, &in.report);
  if (in.description) in.views = views_or_throw(*in.description);
  result.mesh_warnings = in.report.warnings();
  return in;
}

}  // namespace

CutResult cut_scene(const CutOptions& options) {
  CutResult result;
  if (const std::string problem = options.grid.check(); !problem.empty()) throw SceneError(problem);
  CutInputs in;
  try {
    in = read_cut_inputs(options, result);
  } catch (const SceneError&) {
    throw;
  } catch (const std::exception& e) {  // a mesh reader's own error: still bad input, nothing written
    throw SceneError(e.what());
  }
  std::vector<Tile> tiles;
  for (const GridCell& cell : grid_cells(in.mesh.bounds(), options.grid)) {
    TriangleMesh part = extract_cell(in.mesh, cell);
    if (part.faces.empty()) {
      result.empty_cells.push_back(cell.id);
      continue;
    }
    Tile tile;
    tile.id = cell.id;
    tile.mesh_path = options.out / "tiles" / ("tile_" + cell.id + ".ply");
    tile.box = part.bounds();
    tile.box.min += in.origin;
    tile.box.max += in.origin;
    // extract_cell copies the faces of the band into both tiles; delivery keeps each in one.
    tile.cell = cell.cell.shifted(-in.origin.x(), -in.origin.y());
    tile.overlap = TileOverlap::Copied;
    CutTile made{cell.id, part.num_faces(), std::nullopt};
    if (in.description) {
      made.cameras = assign_cameras(tile.box, in.views, options.assign);
      for (std::size_t v : made.cameras->views) tile.cameras.push_back(in.views[v].name);
    }
    fs::create_directories(tile.mesh_path.parent_path());
    save_ply(part, tile.mesh_path, in.origin);
    result.tiles.push_back(std::move(made));
    tiles.push_back(std::move(tile));
  }
  write_tiles_json(tiles, options.out / "tiles.json");
  if (in.description) {
    in.description->tiles = options.out / "tiles.json";
    write_scene_json(*in.description, options.out / "scene.json");
    result.wrote_scene_json = true;
  }
  return result;
}

}  // namespace utx::scene
