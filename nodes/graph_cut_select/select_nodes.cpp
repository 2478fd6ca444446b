// GraphCutSelect's three implementations: they share the MRF (selection_problem.h) and differ in
// the solver only, so their energies compare directly.

#include <chrono>
#include <memory>
#include <string>

#include "graph/param_table.h"
#include "nodes/common/candidates.h"
#include "nodes/common/labeling.h"
#include "nodes/common/photo_scores.h"
#include "nodes/common/ports/graph_cut_select.h"
#include "nodes/common/run_inputs.h"
#include "nodes/graph_cut_select/alpha_expansion.h"
#include "nodes/graph_cut_select/icm.h"
#include "nodes/graph_cut_select/register.h"
#include "nodes/graph_cut_select/selection_problem.h"

namespace utx::nodes {
namespace {

enum class Solver { AlphaExpansion, BestView, Icm };

class SelectNode : public graph::Node {
 public:
  // iterations: ICM sweeps at most; expansion: alpha_expansion's limits; both unused by best_view.
  SelectNode(Solver solver, const SelectionOptions& options, int iterations, const ExpansionOptions& expansion = {})
      : solver_(solver), options_(options), iterations_(iterations), expansion_(expansion) {}

  void process(graph::NodeContext& ctx) const override {
    const auto start = std::chrono::steady_clock::now();
    const auto& tile = ctx.in(ports::graph_cut_select::kTile);
    const auto& candidates = ctx.in(ports::graph_cut_select::kCandidates);
    const auto& scores = ctx.in(ports::graph_cut_select::kScores);
    if (!tile.mesh) throw std::invalid_argument("GraphCutSelect: tile " + tile.id + " has no mesh");

    const SelectionProblem problem = build_selection_problem(*tile.mesh, candidates, scores, options_);
    std::vector<std::int32_t> face_view = best_view_labeling(problem);
    const Cost best_view_energy = energy(problem, face_view);
    Cost final_energy = best_view_energy;
    if (solver_ == Solver::AlphaExpansion) {
      ExpansionResult r = alpha_expansion(problem, std::move(face_view), expansion_, ctx);
      face_view = std::move(r.face_view);
      final_energy = r.energy;
      ctx.stat("cycles", r.cycles);
      ctx.stat("moves_accepted", static_cast<double>(r.moves_accepted));
    } else if (solver_ == Solver::Icm) {
      IcmResult r = iterated_conditional_modes(problem, std::move(face_view), iterations_);
      face_view = std::move(r.face_view);
      final_energy = r.energy;
      ctx.stat("sweeps", r.sweeps);
    }

    Labeling labeling;
    labeling.untextured_faces = static_cast<std::size_t>(std::count(face_view.begin(), face_view.end(), kNoView));
    labeling.patches = count_patches(problem.adjacency, face_view);
    labeling.energy = static_cast<double>(final_energy) / kCostScale;
    labeling.face_view = std::move(face_view);

    ctx.stat("faces", static_cast<double>(problem.num_faces()));
    ctx.stat("pairs", static_cast<double>(candidates.entries.size()));
    ctx.stat("labels", static_cast<double>(problem.labels.size()));
    ctx.stat("energy", labeling.energy);
    ctx.stat("best_view_energy", static_cast<double>(best_view_energy) / kCostScale);
    ctx.stat("patches", static_cast<double>(labeling.patches));
    ctx.stat("untextured_faces", static_cast<double>(labeling.untextured_faces));
    ctx.stat("faces_without_candidates", static_cast<double>(problem.faces_without_candidates));
    ctx.stat("faces_all_rejected", static_cast<double>(problem.faces_all_rejected));
    ctx.stat("seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (labeling.untextured_faces > 0)
      ctx.warn("tile " + tile.id + ": " + std::to_string(labeling.untextured_faces) + " faces left untextured (" +
               std::to_string(problem.faces_without_candidates) + " without candidates, " +
               std::to_string(problem.faces_all_rejected) + " with every candidate rejected)");
    ctx.out(ports::graph_cut_select::kLabeling, std::move(labeling));
  }

 private:
  Solver solver_;
  SelectionOptions options_;
  int iterations_ = 0;
  ExpansionOptions expansion_;
};

// The MRF's parameters, taken by the three built-in solvers (not by every GraphCutSelect: a
// plugin may choose views without an MRF).
const graph::ParamTable<SelectionOptions>& selection_params() {
  static const auto table =
      graph::ParamTable<SelectionOptions>()
          .real("potts_weight", &SelectionOptions::potts_weight, 0.0, 1e3,
                "cost of an edge between faces of different views (data costs are in [0, 1])")
          .choice("normalization", &SelectionOptions::normalization,
                  {{"percentile", QualityNormalization::Percentile}, {"face_max", QualityNormalization::FaceMax}},
                  "data cost 1 - quality / norm; norm: the tile's 99.5th quality percentile (MVS-Texturing) or the "
                  "face's best");
  return table;
}

const graph::ParamTable<ExpansionOptions>& expansion_params() {
  static const auto table =
      graph::ParamTable<ExpansionOptions>()
          .integer("max_cycles", &ExpansionOptions::max_cycles, 1, 1000, "expansion cycles over all views at most")
          .real("min_cycle_gain", &ExpansionOptions::min_cycle_gain, 0.0, 1.0,
                "a cycle lowering the energy by this fraction or less is the last; 0: until no decrease");
  return table;
}

struct IcmOptions {
  int max_sweeps = 20;
};

const graph::ParamTable<IcmOptions>& icm_params() {
  static const auto table = graph::ParamTable<IcmOptions>().integer("max_sweeps", &IcmOptions::max_sweeps, 1, 1000,
                                                                    "sweeps over all faces at most");
  return table;
}

graph::NodeImpl select_impl(std::string impl, std::string doc) {
  graph::NodeImpl d;
  d.type = "GraphCutSelect";
  d.impl = std::move(impl);
  d.doc = std::move(doc);
  d.params = selection_params().specs();
  return d;
}

}  // namespace

void register_graph_cut_select(graph::Registry& registry) {
  graph::NodeType t;
  t.type = "GraphCutSelect";
  t.doc = "Chooses one view per face (or none: untextured) from its candidates that are not outliers.";
  t.scope = graph::Scope::PerTile;
  t.inputs = {ports::graph_cut_select::kTile.spec(), ports::graph_cut_select::kCandidates.spec(),
              ports::graph_cut_select::kScores.spec()};
  t.outputs = {ports::graph_cut_select::kLabeling.spec()};
  registry.add_type(std::move(t));
  {
    auto d = select_impl("alpha_expansion",
                         "One view per face minimising data cost + Potts smoothness over edge-adjacent faces, by "
                         "alpha-expansion on Boykov-Kolmogorov max-flow. A face may take only its candidates "
                         "that passed the photo-consistency test; faces with none stay untextured.");
    d.default_impl = true;
    d.version = 2;  // 2: cycles stop at min_cycle_gain
    d.params = graph::concat_params(std::move(d.params), expansion_params().specs());
    d.create = [](const graph::Params& p) {
      return std::make_unique<SelectNode>(Solver::AlphaExpansion, selection_params().read(p), 0,
                                          expansion_params().read(p));
    };
    registry.add_impl(std::move(d));
  }
  {
    auto d = select_impl("best_view", "The lowest data cost per face, no smoothness (for comparison).");
    d.create = [](const graph::Params& p) {
      return std::make_unique<SelectNode>(Solver::BestView, selection_params().read(p), 0);
    };
    registry.add_impl(std::move(d));
  }
  {
    auto d = select_impl("icm", "Greedy iterated conditional modes from the best views (for comparison).");
    d.params = graph::concat_params(std::move(d.params), icm_params().specs());
    d.create = [](const graph::Params& p) {
      return std::make_unique<SelectNode>(Solver::Icm, selection_params().read(p), icm_params().read(p).max_sweeps);
    };
    registry.add_impl(std::move(d));
  }
}

}  // namespace utx::nodes
