#pragma once
// How the processes (ranks) of one distributed run divide the work of its global nodes, and how a
// tile finds its rank. A node calls these as collectives: every rank calls the same functions, in
// the same order, with the same stage names. In a run of one process (the default) they run the
// work right there, so a node written against WorkShare behaves exactly as it did without it.
//
//   // DepthRender: batches of views spread over the ranks, whichever asks first.
//   ctx.share().split("DepthRender", batches, [&](std::size_t b) { render_batch(b); });
//   // SceneIndex: built once; the other ranks load it when rank 0 has written it.
//   ctx.share().on_first_rank("SceneIndex", [&] { build_and_save(); });

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace utx::graph {

// A stage failed on some rank (this one or another): names the rank and the cause.
class WorkShareError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class WorkShare {
 public:
  virtual ~WorkShare() = default;
  virtual int rank() const { return 0; }
  virtual int ranks() const { return 1; }

  // Items 0..count-1 of `stage`, each handed to the first rank that asks, one at a time; returns
  // when every rank has finished its items. An item that throws stops the hand-out on every rank;
  // that rank rethrows its own exception, the others throw WorkShareError naming it. One process:
  // the items in order.
  virtual void split(const std::string& stage, std::size_t count, const std::function<void(std::size_t)>& item);

  // `produce` runs on rank 0, which goes on as soon as it is done; the other ranks return once it
  // has finished (its files are then there to read), and throw WorkShareError if it failed.
  virtual void on_first_rank(const std::string& stage, const std::function<void()>& produce);
};

// The share of a run of one process.
WorkShare& single_process_share();

}  // namespace utx::graph
