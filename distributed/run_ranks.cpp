#include "distributed/run_ranks.h"

#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "graph/progress.h"
#include "graph/run_report.h"
#ifdef UTEXGEN_WITH_MPI
#include "distributed/mpi_run.h"
#endif

namespace utx::distributed {

#ifdef UTEXGEN_WITH_MPI
namespace {

// Rank 0's display of a distributed run: its executor knows only rank 0's tiles when it finishes,
// so the end of the run is announced once the other ranks' reports are merged in.
class RunEndAfterMerge final : public graph::ProgressSink {
 public:
  explicit RunEndAfterMerge(graph::ProgressSink& sink) : sink_(sink) {}
  void run_started(const std::string& pipeline, std::size_t tiles) override { sink_.run_started(pipeline, tiles); }
  void node_started(const std::string& node, const std::string& tile) override { sink_.node_started(node, tile); }
  void node_finished(const std::string& node, const std::string& tile, graph::NodeRunStatus status) override {
    sink_.node_finished(node, tile, status);
  }
  void progress(const graph::ProgressEvent& event) override { sink_.progress(event); }
  void tile_finished(const std::string& tile, graph::TileStatus status) override { sink_.tile_finished(tile, status); }
  void run_finished(const graph::RunReport&) override {}
  void merged_run_finished(const graph::RunReport& report) { sink_.run_finished(report); }

 private:
  graph::ProgressSink& sink_;
};

}  // namespace

struct RunRanks::Mpi {
  std::unique_ptr<MpiRun> run;
  // One tile phase's state.
  std::optional<RunEndAfterMerge> merged_progress;
  std::mutex remote_mutex;
  std::map<std::string, graph::TileReport> remote_reports;  // rank 0: tiles other ranks ran, by id
  bool tile_phase_over = false;                             // this rank reached the end with the others
  std::string ranks_failure;                                // what failed on some rank, if anything
};

std::unique_ptr<RunRanks> RunRanks::start_mpi(std::atomic<bool>* cancel) {
  auto ranks = std::make_unique<RunRanks>();
  ranks->mpi_ = std::make_unique<Mpi>();
  ranks->mpi_->run = MpiRun::start(cancel);
  return ranks;
}

int RunRanks::rank() const { return mpi_ ? mpi_->run->rank() : 0; }
int RunRanks::count() const { return mpi_ ? mpi_->run->ranks() : 1; }
graph::WorkShare& RunRanks::share() { return mpi_ ? mpi_->run->share() : graph::single_process_share(); }

void RunRanks::could_not_start() {
  if (mpi_) mpi_->run->stop_everything("rank " + std::to_string(rank()) + " could not start its run");
}

RunRanks::TilePhase RunRanks::wire_tile_phase(graph::ExecutorOptions& options, graph::TileSource& source,
                                              std::vector<std::size_t> order, bool stop_on_failure,
                                              TileHandlers handlers) {
  options.share = &share();
  if (!mpi_) {
    options.on_tile_done = std::move(handlers.finished_here);
    return TilePhase(*this);
  }
  Mpi& mpi = *mpi_;
  MpiRun& run = *mpi.run;
  graph::ProgressSink* display = options.progress;
  if (display != nullptr) options.progress = &mpi.merged_progress.emplace(*display);
  const bool lead_rank = lead();
  options.on_tile_done = [&run, lead_rank, stop_on_failure, here = std::move(handlers.finished_here)](
                             const graph::TileOutcome& outcome) {
    if (!lead_rank) {
      run.send_to_first_rank({{"tile_report", graph::tile_report_to_json(outcome.report)}});
      return;
    }
    if (stop_on_failure && outcome.report.status == graph::TileStatus::Failed) run.halt_tiles();
    here(outcome);
  };
  if (lead_rank)
    run.set_message_handler([&mpi, &run, stop_on_failure, display, elsewhere = std::move(handlers.finished_elsewhere)](
                                int rank, const nlohmann::json& message) {
      graph::TileReport tile = graph::tile_report_from_json(message.at("tile_report"));
      if (stop_on_failure && tile.status == graph::TileStatus::Failed) run.halt_tiles();
      if (tile.status == graph::TileStatus::Failed && tile.error.find("(rank ") == std::string::npos)
        tile.error += " (rank " + std::to_string(rank) + ")";
      elsewhere(tile);
      if (display != nullptr) display->tile_finished(tile.tile, tile.status);
      std::lock_guard guard(mpi.remote_mutex);
      mpi.remote_reports[tile.tile] = std::move(tile);
    });
  source.next = [&run, order = std::move(order)]() -> std::optional<std::size_t> {
    const auto k = run.next_tile(order.size());
    if (!k) return std::nullopt;
    return order.at(*k);
  };
  options.after_tile_phase = [&mpi] {
    mpi.ranks_failure = mpi.run->tiles_finished({});
    mpi.tile_phase_over = true;
  };
  return TilePhase(*this);
}

void RunRanks::TilePhase::finish(graph::RunReport& report) {
  if (ranks_ == nullptr || !ranks_->mpi_) return;
  Mpi& mpi = *ranks_->mpi_;
  if (!mpi.tile_phase_over) {
    // The run ended before its tile phase (a global node failed, a cancel): the others must not
    // wait for this rank in a stage it will not reach.
    if (!report.failure.empty()) mpi.run->stop_everything(report.failure);
    mpi.ranks_failure = mpi.run->tiles_finished(report.failure);
  }
  if (report.failure.empty() && !mpi.ranks_failure.empty()) report.failure = mpi.ranks_failure;
  std::lock_guard guard(mpi.remote_mutex);
  for (graph::TileReport& tile : report.tiles) {
    auto it = mpi.remote_reports.find(tile.tile);
    if (it != mpi.remote_reports.end()) tile = std::move(it->second);
  }
  if (mpi.merged_progress) mpi.merged_progress->merged_run_finished(report);
}

RunRanks::TilePhase::~TilePhase() {
  if (ranks_ == nullptr || !ranks_->mpi_) return;
  // The handler captured the caller's scope, which ends with this phase.
  if (ranks_->lead()) ranks_->mpi_->run->set_message_handler({});
}

#else  // one process only

struct RunRanks::Mpi {};

std::unique_ptr<RunRanks> RunRanks::start_mpi(std::atomic<bool>*) {
  throw std::runtime_error(
      "started as one of several MPI ranks, but this utexgen was built without MPI (install libopenmpi-dev and "
      "build again)");
}

int RunRanks::rank() const { return 0; }
int RunRanks::count() const { return 1; }
graph::WorkShare& RunRanks::share() { return graph::single_process_share(); }
void RunRanks::could_not_start() {}

RunRanks::TilePhase RunRanks::wire_tile_phase(graph::ExecutorOptions& options, graph::TileSource&,
                                              std::vector<std::size_t>, bool, TileHandlers handlers) {
  options.share = &share();
  options.on_tile_done = std::move(handlers.finished_here);
  return TilePhase(*this);
}

void RunRanks::TilePhase::finish(graph::RunReport&) {}
RunRanks::TilePhase::~TilePhase() = default;

#endif

RunRanks::RunRanks() = default;
RunRanks::~RunRanks() = default;

}  // namespace utx::distributed
