#pragma once
// Rank 0's book of a distributed run: hands out the items of each stage (views to render, tiles to
// texture) one at a time, learns when every rank has finished a stage, and keeps the first failure.
// It knows nothing of the transport: MPI messages from the other ranks and rank 0's own threads
// call it alike (docs/distributed.md).

#include <cstddef>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace utx::distributed {

class Coordinator {
 public:
  // Called once every rank has finished the stage: empty, or what failed ("rank 2: ...").
  using StageDone = std::function<void(const std::string& failure, bool cancelled)>;

  explicit Coordinator(int ranks);

  // The next item of `stage`, or nullopt when none is left (or the stage was halted). Every rank
  // must give the same count; a rank that gives another fails the stage.
  std::optional<std::size_t> claim(int rank, const std::string& stage, std::size_t count);
  enum class Wait {
    UnlessStopped,  // for every rank; a stop (cancel or failure) elsewhere ends the wait at once
    ForEveryRank,   // always for every rank: the run's last stage, whose reports must all arrive
    ForFirstRank,   // for rank 0 only (what it produced is there to read); a stop ends it too
  };
  // `rank` is through with `stage` (`error` empty: it succeeded). `done` is called once, when the
  // last rank is through, from the thread of that rank's call (at once if it is this one).
  void finish(int rank, const std::string& stage, const std::string& error, StageDone done,
              Wait wait = Wait::UnlessStopped);
  // No more items of `stage` are handed out (on_error: stop after a failed tile).
  void halt(const std::string& stage);
  // A rank was interrupted (`cancelled`) or cannot go on (its run failed outside any stage, so it
  // will not reach the collectives the others wait in): every stage halts, and every finish, now or
  // later, returns at once with the reason instead of waiting for the other ranks.
  void stop(int rank, const std::string& reason, bool cancelled);
  bool cancelled() const;

 private:
  struct Stage {
    std::optional<std::size_t> count;
    std::size_t next = 0;
    bool halted = false;
    std::string failure;
    std::set<int> finished;
    std::vector<StageDone> waiting;        // Wait::UnlessStopped
    std::vector<StageDone> waiting_every;  // Wait::ForEveryRank
    std::vector<StageDone> waiting_first;  // Wait::ForFirstRank
  };

  int ranks_;
  mutable std::mutex mutex_;
  std::map<std::string, Stage> stages_;
  bool stopped_ = false;
  bool cancelled_ = false;
  std::string stop_reason_;
};

}  // namespace utx::distributed
