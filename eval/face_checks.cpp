#include "eval/face_checks.h"

#include <cmath>
#include <fstream>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "eval/json_file.h"

namespace utx::eval {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

Eigen::Vector3d vec3(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

}  // namespace

bool CarBox::blocks(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max) const {
  // Slab test in the car's frame.
  const double c = std::cos(heading), s = std::sin(heading);
  auto local = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z()); };
  const Eigen::Vector3d o = local(origin - centre), d = local(direction);
  const Eigen::Vector3d lo(-0.5 * length, -0.5 * width, -0.3), hi(0.5 * length, 0.5 * width, height);
  double t0 = 0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-12) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

std::map<std::string, PhotoTruth> read_photo_truth(const fs::path& truth_dir) {
  std::map<std::string, PhotoTruth> photos;
  const fs::path truth_file = truth_dir / "truth.json", moving_file = truth_dir / "moving_objects.json";
  const json truth = read_json_file(truth_file);
  try {
    for (const json& p : truth.at("photos")) photos[p.at("name").get<std::string>()].true_centre = vec3(p.at("true_center"));
  } catch (const json::exception& e) {
    throw ResultError(truth_file.string() + ": photos: " + e.what());
  }
  const json moving = read_json_file(moving_file);
  try {
    for (const json& p : moving.at("photos")) {
      const std::string name = p.at("photo").get<std::string>();
      for (const json& c : p.at("cars"))
        photos[name].cars.push_back({vec3(c.at("center")), c.at("heading").get<double>(), c.at("length").get<double>(),
                                     c.at("width").get<double>(), c.at("height").get<double>()});
    }
  } catch (const json::exception& e) {
    throw ResultError(moving_file.string() + ": photos: " + e.what());
  }
  return photos;
}

namespace {

// The photo each OBJ face was textured from, by the sidecar beside the OBJ.
struct FaceViews {
  std::vector<const PhotoTruth*> view_truth;  // per sidecar view
  std::vector<int> face_view;                 // per OBJ face: index into view_truth, or -1
};

std::optional<FaceViews> read_face_views(const TexturedMesh& mesh, const std::map<std::string, PhotoTruth>& photos) {
  fs::path sidecar = mesh.obj_path;
  sidecar.replace_extension(".faces.json");
  if (!fs::exists(sidecar)) return std::nullopt;
  const json record = read_json_file(sidecar);
  FaceViews out;
  try {
    for (const json& v : record.at("views")) {
      auto it = photos.find(v.get<std::string>());
      if (it == photos.end()) throw ResultError(sidecar.string() + ": view '" + v.get<std::string>() + "' is not a photo of the scene");
      out.view_truth.push_back(&it->second);
    }
    out.face_view = record.at("face_view").get<std::vector<int>>();
  } catch (const json::exception& e) {
    throw ResultError(sidecar.string() + ": " + e.what());
  }
  if (out.face_view.size() != mesh.obj_faces)
    throw ResultError(sidecar.string() + ": face_view has " + std::to_string(out.face_view.size()) + " entries, the OBJ has " +
                      std::to_string(mesh.obj_faces) + " faces");
  for (int v : out.face_view)
    if (v < -1 || v >= static_cast<int>(out.view_truth.size()))
      throw ResultError(sidecar.string() + ": face_view entry " + std::to_string(v) + " out of range");
  return out;
}

// Tile meshes are not the truth: a ray to a face's centroid may end this far before it.
double truth_tolerance(double distance) { return 0.25 + 0.002 * distance; }

constexpr double kSeenTolerance = 0.05;

}  // namespace

json check_faces(const std::vector<TexturedMesh>& meshes, const scene::RayCaster& truth,
                 const std::map<std::string, PhotoTruth>& photos) {
  std::size_t with_view = 0, occluded = 0, covered = 0, sidecars = 0;
  for (const TexturedMesh& mesh : meshes) {
    const std::optional<FaceViews> record = read_face_views(mesh, photos);
    if (!record) continue;
    ++sidecars;
    const std::vector<const PhotoTruth*>& view_truth = record->view_truth;
    const std::vector<int>& face_view = record->face_view;

    std::vector<std::uint8_t> flags(mesh.mesh.num_faces(), 0);  // bit 0: has view, 1: occluded, 2: car
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.mesh.num_faces()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f) {
        const int v = face_view[mesh.source_face[f]];
        if (v < 0) continue;
        const PhotoTruth& photo = *view_truth[static_cast<std::size_t>(v)];
        const Eigen::Vector3d target = mesh.mesh.face_centroid(f);
        const Eigen::Vector3d to = target - photo.true_centre;
        const double distance = to.norm();
        const Eigen::Vector3d dir = to / distance;
        const double tolerance = truth_tolerance(distance);
        std::uint8_t flag = 1;
        if (truth.occluded(photo.true_centre.cast<float>(), dir.cast<float>(), 0.0f, static_cast<float>(distance - tolerance))) flag |= 2;
        for (const CarBox& car : photo.cars)
          if (car.blocks(photo.true_centre, dir, distance - 0.05)) flag |= 4;
        flags[f] = flag;
      }
    });
    for (std::uint8_t flag : flags) {
      with_view += flag & 1;
      occluded += (flag >> 1) & 1;
      covered += (flag >> 2) & 1;
    }
  }
  if (sidecars == 0) return {{"faces_json", false}};
  return {{"faces_json", true},
          {"faces_with_view", with_view},
          {"visibility_errors", occluded},
          {"visibility_error_rate", with_view ? static_cast<double>(occluded) / with_view : 0.0},
          {"occluder_faces", covered},
          {"occluder_rate", with_view ? static_cast<double>(covered) / with_view : 0.0}};
}

json check_unseen_faces(const std::vector<TexturedMesh>& meshes, const scene::RayCaster& truth,
                        const std::map<std::string, PhotoTruth>& photos, const std::vector<scene::View>& views) {
  std::vector<std::pair<const scene::View*, const PhotoTruth*>> cameras;
  for (const scene::View& view : views) {
    const auto it = photos.find(view.name);
    if (it != photos.end()) cameras.emplace_back(&view, &it->second);
  }
  std::size_t unseen = 0, seen = 0, sidecars = 0;
  for (const TexturedMesh& mesh : meshes) {
    const std::optional<FaceViews> record = read_face_views(mesh, photos);
    if (!record) continue;
    ++sidecars;
    std::vector<std::uint8_t> flags(mesh.mesh.num_faces(), 0);  // bit 0: unseen, bit 1: a photo sees it
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.mesh.num_faces()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f) {
        if (record->face_view[mesh.source_face[f]] >= 0) continue;
        flags[f] = 1;
        const Eigen::Vector3d target = mesh.mesh.face_centroid(f), normal = mesh.mesh.face_normal(f);
        for (const auto& [view, photo] : cameras) {
          Eigen::Vector2d pixel;
          if (!view->camera.project(target, pixel) || !view->camera.in_image(pixel)) continue;
          const Eigen::Vector3d to = target - photo->true_centre;
          const double distance = to.norm();
          const Eigen::Vector3d dir = to / distance;
          if (normal.dot(dir) >= 0) continue;  // seen from behind
          // Only a tight allowance for the tile mesh's jitter here: a generous one would count
          // faces just behind an occluding edge as seen.
          if (truth.occluded(photo->true_centre.cast<float>(), dir.cast<float>(), 0.0f,
                             static_cast<float>(distance - kSeenTolerance)))
            continue;
          bool behind_car = false;
          for (const CarBox& car : photo->cars) behind_car = behind_car || car.blocks(photo->true_centre, dir, distance - 0.05);
          if (behind_car) continue;
          flags[f] |= 2;
          break;
        }
      }
    });
    for (const std::uint8_t flag : flags) {
      unseen += flag & 1;
      seen += (flag >> 1) & 1;
    }
  }
  if (sidecars == 0) return json::object();
  return {{"unseen_faces", unseen},
          {"unseen_seen_by_a_photo", seen},
          {"unseen_seen_rate", unseen ? static_cast<double>(seen) / unseen : 0.0}};
}

}  // namespace utx::eval
