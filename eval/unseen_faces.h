#pragma once
// Faces written without a photo behind them: those a tool filled from the surface around them
// (utexgen lists them in its per-face sidecar) and those left untextured; how much of the
// evaluation images they take, and how the filled ones score against the photo-textured ones.

#include <array>
#include <cstddef>

#include <nlohmann/json.hpp>

#include "eval/compare.h"
#include "eval/result_render.h"
#include "eval/textured_mesh.h"

namespace utx::eval {

// Sets mesh.face_filled from the "filled_faces" of the sidecar beside the OBJ (<stem>.faces.json),
// all zero when there is none. Throws ResultError naming the sidecar when an entry is no OBJ face.
void mark_filled_faces(TexturedMesh& mesh);

struct UnseenTally {
  std::size_t faces = 0, filled_faces = 0, untextured_faces = 0;  // OBJ faces
  // Sample fractions summed over the pixels the reference covers.
  double reference_pixels = 0, filled_pixels = 0, untextured_pixels = 0;
  ErrorStats filled;  // valid pixels whose samples all hit filled faces
  ErrorStats photo;   // valid pixels no sample of which hits a filled face

  void add_faces(const TexturedMesh& mesh);
  void add_pixels(const ImagePair& pair, const ResultRender& render, const std::array<double, 3>& gain,
                  double gross_threshold);
  nlohmann::json to_json() const;
};

}  // namespace utx::eval
