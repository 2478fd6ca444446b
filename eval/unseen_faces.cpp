#include "eval/unseen_faces.h"

#include <filesystem>
#include <string>
#include <vector>

#include "eval/json_file.h"

namespace utx::eval {

void mark_filled_faces(TexturedMesh& mesh) {
  mesh.face_filled.assign(mesh.mesh.num_faces(), 0);
  std::filesystem::path sidecar = mesh.obj_path;
  sidecar.replace_extension(".faces.json");
  if (!std::filesystem::exists(sidecar)) return;
  const nlohmann::json record = read_json_file(sidecar);
  std::vector<std::size_t> filled;
  try {
    filled = record.value("filled_faces", std::vector<std::size_t>());
  } catch (const nlohmann::json::exception& e) {
    throw ResultError(sidecar.string() + ": filled_faces: " + e.what());
  }
  std::vector<std::uint8_t> obj_face_filled(mesh.obj_faces, 0);
  for (const std::size_t k : filled) {
    if (k >= mesh.obj_faces)
      throw ResultError(sidecar.string() + ": filled_faces entry " + std::to_string(k) + " is beyond the OBJ's " +
                        std::to_string(mesh.obj_faces) + " faces");
    obj_face_filled[k] = 1;
  }
  for (std::size_t f = 0; f < mesh.mesh.num_faces(); ++f) mesh.face_filled[f] = obj_face_filled[mesh.source_face[f]];
}

void UnseenTally::add_faces(const TexturedMesh& mesh) {
  // Triangles of one OBJ face are consecutive and share its material.
  for (std::size_t f = 0; f < mesh.mesh.num_faces(); ++f) {
    if (f > 0 && mesh.source_face[f] == mesh.source_face[f - 1]) continue;
    ++faces;
    if (mesh.face_texture[f] < 0)
      ++untextured_faces;
    else if (!mesh.face_filled.empty() && mesh.face_filled[f])
      ++filled_faces;
  }
}

void UnseenTally::add_pixels(const ImagePair& pair, const ResultRender& render, const std::array<double, 3>& gain,
                             double gross_threshold) {
  const std::size_t n = pair.valid.size();
  std::vector<std::uint8_t> only_filled(n, 0), no_filled(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    only_filled[p] = render.filled[p] >= 0.999f;
    no_filled[p] = render.filled[p] == 0.0f;
    if (!pair.reference_mask[p]) continue;
    reference_pixels += 1;
    filled_pixels += render.filled[p];
    untextured_pixels += render.untextured[p];
  }
  filled.add(error_stats(pair, gain, gross_threshold, only_filled));
  photo.add(error_stats(pair, gain, gross_threshold, no_filled));
}

nlohmann::json UnseenTally::to_json() const {
  const auto share = [&](double pixels) { return reference_pixels > 0 ? pixels / reference_pixels : 0.0; };
  return {{"faces", faces},
          {"filled_faces", filled_faces},
          {"untextured_faces", untextured_faces},
          {"filled_pixel_share", share(filled_pixels)},
          {"untextured_pixel_share", share(untextured_pixels)},
          {"filled_pixels", filled.pixels},
          {"filled_mae", filled.mae()},
          {"filled_gross_error_rate", filled.gross_rate()},
          {"photo_pixels", photo.pixels},
          {"photo_psnr", photo.psnr()},
          {"photo_mae", photo.mae()},
          {"filled_error_ratio", filled.pixels && photo.mae() > 0 ? filled.mae() / photo.mae() : 0.0}};
}

}  // namespace utx::eval
