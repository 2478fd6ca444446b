#pragma once
// `utexgen eval`: scoring a textured result against a synth scene's truth, or against held-out
// photos of any scene. Both write eval.json, index.html and PNG renders into the report folder
// and return the same numbers as JSON.

#include <filesystem>

#include <nlohmann/json.hpp>

namespace utx::eval {

struct EvalOptions {
  std::filesystem::path scene;   // synth scene folder (truth/) or, with holdout, any scene.json folder
  std::filesystem::path result;  // every *.obj below it is part of the result
  std::filesystem::path report;  // default: result/eval
  int holdout = 0;               // > 1: held-out photo mode (eval/holdout.h)
  int holdout_fold = -1;         // which residue is held out; -1: K - 1
  int supersample = 0;           // 0: the synth preset's (truth mode), 2 (held-out mode)
  double gross_threshold = 0.15;
  int border_px = 3;             // seam band half-width
  int jump_offset_px = 6;        // colour jump measured from this far on either side of a border
  int jump_span_px = 10;         // ... at this many consecutive offsets (6..15 px)
  // Held-out mode: the scene whose tile boxes place the border lines (an untiled run scored on
  // the tiled scene's lines); empty: `scene`.
  std::filesystem::path seam_tiles;
  bool write_images = true;
};

nlohmann::json evaluate_truth(const EvalOptions& options);
nlohmann::json evaluate_holdout(const EvalOptions& options);

}  // namespace utx::eval
