// PhotoConsistency / mean_shift: data term and Waechter's colour outlier test per candidate pair.

#include <chrono>
#include <memory>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "graph/param_table.h"
#include "nodes/common/candidates.h"
#include "nodes/common/photo_scores.h"
#include "nodes/common/ports/photo_consistency.h"
#include "nodes/common/run_inputs.h"
#include "nodes/photo_consistency/color_outliers.h"
#include "nodes/photo_consistency/face_view_sampling.h"
#include "nodes/photo_consistency/register.h"

namespace utx::nodes {
namespace {

enum class DataTerm { Gradient, Area };

struct MeanShiftNodeOptions {
  DataTerm data_term = DataTerm::Gradient;
  bool outlier_test = true;
};

const graph::ParamTable<MeanShiftNodeOptions>& mean_shift_node_params() {
  static const auto table =
      graph::ParamTable<MeanShiftNodeOptions>()
          .choice("data_term", &MeanShiftNodeOptions::data_term, {{"gradient", DataTerm::Gradient}, {"area", DataTerm::Area}},
                  "gradient: Sobel magnitude integrated over the projection (Gal et al.); area: projected area")
          .boolean("outlier_test", &MeanShiftNodeOptions::outlier_test,
                   "run the colour outlier test (off: only unusable pairs are outliers)");
  return table;
}

const graph::ParamTable<ColorOutlierOptions>& color_outlier_params() {
  static const auto table =
      graph::ParamTable<ColorOutlierOptions>()
          .real("gauss_threshold", &ColorOutlierOptions::gauss_threshold, 0.0, 1.0,
                "views whose Gaussian value exp(-d^2/2) is not above this are outliers")
          .integer("max_iterations", &ColorOutlierOptions::max_iterations, 1, 100, "mean-shift iterations at most")
          .integer("min_inliers", &ColorOutlierOptions::min_inliers, 2, 1000,
                   "no test below this many views; never keep fewer inliers")
          .real("variance_floor", &ColorOutlierOptions::variance_floor, 0.0, 1.0,
                "added to the colour covariance diagonal (linear RGB squared)")
          .boolean("leave_one_out", &ColorOutlierOptions::leave_one_out,
                   "judge each inlier against the other inliers' statistics (off: Waechter's original, which cannot "
                   "reject a single outlier among fewer than 12 views)");
  return table;
}

class MeanShiftPhotoConsistency : public graph::Node {
 public:
  MeanShiftPhotoConsistency(const MeanShiftNodeOptions& node, const ColorOutlierOptions& outliers)
      : data_term_(node.data_term), outlier_test_(node.outlier_test), options_(outliers) {}

  void process(graph::NodeContext& ctx) const override {
    const auto start = std::chrono::steady_clock::now();
    const auto& scene = ctx.in(ports::photo_consistency::kScene);
    const auto& tile = ctx.in(ports::photo_consistency::kTile);
    const auto& candidates = ctx.in(ports::photo_consistency::kCandidates);
    if (!scene.scene || !scene.images) throw std::invalid_argument("PhotoConsistency: the scene has no views or image store");
    if (!tile.mesh) throw std::invalid_argument("PhotoConsistency: tile " + tile.id + " has no mesh");

    FaceViewSamples samples = sample_face_views(scene, *tile.mesh, candidates, ctx);
    ctx.progress(0.8, "colour outlier test");

    PhotoScores scores;
    scores.quality = data_term_ == DataTerm::Area ? samples.projected_area : samples.gradient_integral;
    scores.mean_color = std::move(samples.mean_color);
    scores.outlier.resize(candidates.entries.size());
    for (std::size_t e = 0; e < scores.outlier.size(); ++e) {
      scores.outlier[e] = samples.usable[e] ? 0 : 1;
      if (!samples.usable[e]) scores.quality[e] = 0;
    }

    if (outlier_test_) {
      tbb::parallel_for(std::size_t{0}, candidates.num_faces(), [&](std::size_t f) {
        const std::size_t begin = candidates.face_offsets[f];
        const std::size_t end = candidates.face_offsets[f + 1];
        if (end == begin) return;
        const std::span<const Eigen::Vector3f> colors(scores.mean_color.data() + begin, end - begin);
        const std::span<const std::uint8_t> usable(samples.usable.data() + begin, end - begin);
        const ColorOutlierResult r = find_color_outliers(colors, usable, options_);
        for (std::size_t k = 0; k < r.inlier.size(); ++k)
          if (!r.inlier[k]) scores.outlier[begin + k] = 1;
      });
    }

    std::size_t unusable = 0, outliers = 0, faces_with_outliers = 0;
    for (std::size_t f = 0; f < candidates.num_faces(); ++f) {
      bool any = false;
      for (std::size_t e = candidates.face_offsets[f]; e < candidates.face_offsets[f + 1]; ++e) {
        if (!samples.usable[e]) {
          ++unusable;
        } else if (scores.outlier[e]) {
          ++outliers;
          any = true;
        }
      }
      faces_with_outliers += any ? 1 : 0;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ctx.stat("pairs", static_cast<double>(candidates.entries.size()));
    ctx.stat("unusable_pairs", static_cast<double>(unusable));
    ctx.stat("outlier_pairs", static_cast<double>(outliers));
    ctx.stat("faces_with_outliers", static_cast<double>(faces_with_outliers));
    ctx.stat("pixels_read", static_cast<double>(samples.pixels_read));
    ctx.stat("seconds", seconds);
    if (unusable > 0)
      ctx.warn(std::to_string(unusable) + " candidate pairs project behind the camera or outside their photo");
    ctx.out(ports::photo_consistency::kScores, std::move(scores));
  }

 private:
  DataTerm data_term_;
  bool outlier_test_;
  ColorOutlierOptions options_;
};

}  // namespace

void register_photo_consistency(graph::Registry& registry) {
  graph::NodeType t;
  t.type = "PhotoConsistency";
  t.doc = "Scores every candidate (face, view) pair: how good the view's photo of the face is, its mean colour, "
          "and whether it is an outlier the selection must not use.";
  t.scope = graph::Scope::PerTile;
  t.inputs = {ports::photo_consistency::kScene.spec(), ports::photo_consistency::kTile.spec(),
              ports::photo_consistency::kCandidates.spec()};
  t.outputs = {ports::photo_consistency::kScores.spec()};
  registry.add_type(std::move(t));

  graph::NodeImpl d;
  d.type = "PhotoConsistency";
  d.impl = "mean_shift";
  d.default_impl = true;
  d.doc =
      "Per candidate pair: the data term (Sobel gradient-magnitude integral over the face's projection, "
      "or its projected area) and the face's mean colour; then Waechter's mean-shift test marks the "
      "views whose colour disagrees with the other views (moving objects) as outliers.";
  d.params = graph::concat_params(mean_shift_node_params().specs(), color_outlier_params().specs());
  d.create = [](const graph::Params& p) {
    return std::make_unique<MeanShiftPhotoConsistency>(mean_shift_node_params().read(p), color_outlier_params().read(p));
  };
  registry.add_impl(std::move(d));
}

}  // namespace utx::nodes
