#include "distributed/coordinator.h"

#include <stdexcept>

namespace utx::distributed {

Coordinator::Coordinator(int ranks) : ranks_(ranks) {
  if (ranks < 1) throw std::invalid_argument("a distributed run needs at least one rank");
}

std::optional<std::size_t> Coordinator::claim(int rank, const std::string& stage_name, std::size_t count) {
  std::lock_guard lock(mutex_);
  Stage& stage = stages_[stage_name];
  if (!stage.count) stage.count = count;
  if (*stage.count != count) {
    if (stage.failure.empty())
      stage.failure = "rank " + std::to_string(rank) + " counts " + std::to_string(count) + " items of " + stage_name +
                      " where another rank counts " + std::to_string(*stage.count) +
                      " (do all ranks see the same scene and output folder?)";
    stage.halted = true;
  }
  if (stopped_ || stage.halted || stage.next >= *stage.count) return std::nullopt;
  return stage.next++;
}

void Coordinator::finish(int rank, const std::string& stage_name, const std::string& error, StageDone done, Wait wait) {
  std::vector<StageDone> to_call;
  std::string failure;
  bool cancelled = false;
  {
    std::lock_guard lock(mutex_);
    Stage& stage = stages_[stage_name];
    if (!error.empty()) {
      if (stage.failure.empty()) stage.failure = "rank " + std::to_string(rank) + ": " + error;
      stage.halted = true;
    }
    stage.finished.insert(rank);
    switch (wait) {
      case Wait::UnlessStopped: stage.waiting.push_back(std::move(done)); break;
      case Wait::ForEveryRank: stage.waiting_every.push_back(std::move(done)); break;
      case Wait::ForFirstRank: stage.waiting_first.push_back(std::move(done)); break;
    }
    const bool everyone = static_cast<int>(stage.finished.size()) == ranks_;
    if (everyone || stopped_) to_call.swap(stage.waiting);
    if (everyone) {
      for (auto& call : stage.waiting_every) to_call.push_back(std::move(call));
      stage.waiting_every.clear();
    }
    if (stage.finished.contains(0) || stopped_) {
      for (auto& call : stage.waiting_first) to_call.push_back(std::move(call));
      stage.waiting_first.clear();
    }
    failure = stage.failure.empty() && stopped_ ? stop_reason_ : stage.failure;
    cancelled = cancelled_;
  }
  for (auto& call : to_call) call(failure, cancelled);
}

void Coordinator::halt(const std::string& stage_name) {
  std::lock_guard lock(mutex_);
  stages_[stage_name].halted = true;
}

void Coordinator::stop(int rank, const std::string& reason, bool cancelled) {
  std::vector<StageDone> to_call;
  std::string why;
  {
    std::lock_guard lock(mutex_);
    if (stopped_) return;
    stopped_ = true;
    cancelled_ = cancelled;
    stop_reason_ = cancelled ? "interrupted on rank " + std::to_string(rank) : "rank " + std::to_string(rank) + ": " + reason;
    why = stop_reason_;
    for (auto& [name, stage] : stages_) {
      stage.halted = true;
      for (auto& call : stage.waiting) to_call.push_back(std::move(call));
      for (auto& call : stage.waiting_first) to_call.push_back(std::move(call));
      stage.waiting.clear();
      stage.waiting_first.clear();
    }
  }
  for (auto& call : to_call) call(why, cancelled);
}

bool Coordinator::cancelled() const {
  std::lock_guard lock(mutex_);
  return cancelled_;
}

}  // namespace utx::distributed
