// The plugin's entry point: registers GraphCutSelect/nearest_view.
#include "graph/plugin_api.h"
#include "nodes/common/ports/graph_cut_select.h"
#include "nodes/common/run_inputs.h"
#include "plugins/nearest_view/nearest_view.h"

namespace utx::plugins {

namespace {

class NearestViewNode final : public graph::Node {
 public:
  void process(graph::NodeContext& ctx) const override {
    const auto& tile = ctx.in(nodes::ports::graph_cut_select::kTile);
    if (!tile.mesh) throw std::invalid_argument("tile '" + tile.id + "' has no mesh");
    nodes::Labeling labeling =
        select_nearest_views(*tile.mesh, ctx.in(nodes::ports::graph_cut_select::kCandidates), ctx.in(nodes::ports::graph_cut_select::kScores));
    ctx.stat("faces", static_cast<double>(labeling.face_view.size()));
    ctx.stat("untextured_faces", static_cast<double>(labeling.untextured_faces));
    ctx.stat("patches", static_cast<double>(labeling.patches));
    ctx.stat("mrf", 0);  // 0: not an MRF solution, the energy is left at 0
    ctx.out(nodes::ports::graph_cut_select::kLabeling, std::move(labeling));
  }
};

// An implementation of the built-in GraphCutSelect: its ports are the type's contract, so they
// are not declared here (the registry rejects a plugin whose ports would differ).
void register_nearest_view(graph::Registry& registry) {
  graph::NodeImpl d;
  d.type = "GraphCutSelect";
  d.impl = "nearest_view";
  d.version = 1;
  d.doc = "Per face, the non-outlier candidate view with the largest cosine between face normal and viewing "
          "direction (ties: lower view index); no smoothness term, so patches are small. A fast baseline; "
          "the labeling's energy is 0 and the stat 'mrf' is 0 because no MRF is minimised.";
  d.create = [](const graph::Params&) { return std::make_unique<NearestViewNode>(); };
  registry.add_impl(std::move(d));
}

}  // namespace

}  // namespace utx::plugins

UTEXGEN_PLUGIN("nearest_view", utx::plugins::register_nearest_view)
