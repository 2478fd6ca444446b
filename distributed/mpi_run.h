#pragma once
// One process of a run started as `mpirun -np N utexgen run ...` (or srun): MPI set-up, rank 0's
// coordinator thread, and the WorkShare the nodes use. Rank 0 hands out work and collects what the
// other ranks report; every rank runs the same pipeline on its own threads (docs/distributed.md).
//
// Waiting never spins: each wait polls its request and sleeps between polls, so a rank that waits
// for the others leaves the cores to the ranks that work (this machine runs more ranks than cores).

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "graph/work_share.h"

namespace utx::distributed {

class MpiRun {
 public:
  // Rank 0's handler of a message another rank sent with send_to_first_rank() (a finished tile, a
  // progress event); called on the coordinator thread, one message at a time, in the order each
  // rank sent them.
  using MessageHandler = std::function<void(int rank, const nlohmann::json& message)>;

  // MPI_Init_thread. `cancel` is raised here when another rank was interrupted, and an interrupt
  // seen in it here is passed to the other ranks. Throws std::runtime_error when MPI cannot start.
  static std::unique_ptr<MpiRun> start(std::atomic<bool>* cancel);
  ~MpiRun();  // waits for every rank to reach the end, then MPI_Finalize

  int rank() const;
  int ranks() const;
  graph::WorkShare& share();

  // The tile hand-out: the next tile index (largest first is the caller's order), nullopt when none
  // is left or the hand-out was halted.
  std::optional<std::size_t> next_tile(std::size_t tile_count);
  // Collective: returns when every rank has finished its tiles (`error`: this rank's run failed);
  // what failed on a rank, if anything, is returned (not thrown) so that the run can still write
  // its record.
  std::string tiles_finished(const std::string& error);
  // This rank's run failed outside any collective (a global node that is not shared): the other
  // ranks stop waiting for it.
  void stop_everything(const std::string& reason);
  // Rank 0 only: no more tiles are handed out.
  void halt_tiles();

  // Rank 0 only, before the first message may arrive.
  void set_message_handler(MessageHandler handler);
  // Ranks other than 0: delivered to rank 0's handler.
  void send_to_first_rank(const nlohmann::json& message);

  MpiRun(const MpiRun&) = delete;
  MpiRun& operator=(const MpiRun&) = delete;

  class Impl;

 private:
  explicit MpiRun(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace utx::distributed
