#pragma once
// The ranks of one `utexgen run` as the run's driver sees them, with the same calls whether the run
// is one process or the ranks of `mpirun -np N` (docs/distributed.md): who writes what belongs to
// the whole run, how the global nodes share their work, the tile hand-out, where a finished tile's
// report goes, and how rank 0's report takes in the tiles the other ranks ran. Only this file's
// .cpp knows whether the build has MPI.

#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "graph/executor.h"
#include "graph/work_share.h"

namespace utx::distributed {

class RunRanks {
 public:
  // The only process of the run.
  RunRanks();
  // One rank of a run its launcher started as several: MPI set-up, and `cancel` raised when
  // another rank was interrupted. Throws std::runtime_error when MPI cannot start or this utexgen
  // was built without it (the message says so).
  static std::unique_ptr<RunRanks> start_mpi(std::atomic<bool>* cancel);
  ~RunRanks();  // an MPI rank waits here for the others to reach the end
  RunRanks(const RunRanks&) = delete;
  RunRanks& operator=(const RunRanks&) = delete;

  int rank() const;
  int count() const;
  // Rank 0 (or the only process): writes the run's record, report and shared products.
  bool lead() const { return rank() == 0; }
  graph::WorkShare& share();

  // This rank found a problem before its run began: the others stop waiting for it.
  void could_not_start();

  struct TileHandlers {
    // A tile this rank ran; on the ranks other than 0 the report goes to rank 0 instead.
    std::function<void(const graph::TileOutcome&)> finished_here;
    // Rank 0: a tile another rank ran (its failure names the rank).
    std::function<void(const graph::TileReport&)> finished_elsewhere;
  };
  class TilePhase;
  // Wires one tile phase into the executor's options and tile source: the work share, the tiles
  // handed out by rank 0 in `order` (indices into source.tile_ids, most work first), the end of the
  // tile phase that every rank reaches together, tile reports to `handlers`, and no more tiles
  // handed out after a failure when `stop_on_failure`. A progress display in `options` announces
  // the run's end only once TilePhase::finish has merged the other ranks' tiles. One process: only
  // the share and `handlers.finished_here`. The handlers are dropped with the TilePhase.
  [[nodiscard]] TilePhase wire_tile_phase(graph::ExecutorOptions& options, graph::TileSource& source,
                                          std::vector<std::size_t> order, bool stop_on_failure,
                                          TileHandlers handlers);

  class TilePhase {
   public:
    explicit TilePhase(RunRanks& ranks) : ranks_(&ranks) {}
    TilePhase(TilePhase&& other) noexcept : ranks_(other.ranks_) { other.ranks_ = nullptr; }
    TilePhase(const TilePhase&) = delete;
    TilePhase& operator=(const TilePhase&) = delete;
    TilePhase& operator=(TilePhase&&) = delete;
    ~TilePhase();
    // After the executor returned `report`: waits for the other ranks if this one ended before
    // the end of its tile phase, takes a failure of another rank into `report.failure`, and (rank
    // 0) replaces the entries of tiles other ranks ran with their reports.
    void finish(graph::RunReport& report);

   private:
    RunRanks* ranks_;
  };

 private:
  struct Mpi;
  std::unique_ptr<Mpi> mpi_;  // null: one process
};

}  // namespace utx::distributed
