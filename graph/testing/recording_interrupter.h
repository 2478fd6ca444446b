#pragma once
// An Interrupter for tests: keeps every progress report in order and says "cancelled" from the
// n-th check on, so a test can stop an inner function at a chosen point without a run, a thread
// or a clock.

#include <atomic>
#include <cstddef>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "graph/interrupter.h"

namespace utx::graph::testing {

struct ProgressReport {
  double fraction = 0;
  std::string message;
};

class RecordingInterrupter final : public Interrupter {
 public:
  // 0: never cancels.
  explicit RecordingInterrupter(std::size_t cancel_at_check = 0) : cancel_at_check_(cancel_at_check) {}

  void progress(double fraction, std::string_view message) const override {
    std::lock_guard lock(mutex_);
    reports_.push_back({fraction, std::string(message)});
  }
  void check_cancelled() const override {
    const std::size_t n = ++checks_;
    if (cancel_at_check_ != 0 && n >= cancel_at_check_) throw Cancelled();
  }

  std::vector<ProgressReport> reports() const {
    std::lock_guard lock(mutex_);
    return reports_;
  }
  std::size_t checks() const { return checks_.load(); }

 private:
  std::size_t cancel_at_check_;
  mutable std::mutex mutex_;
  mutable std::vector<ProgressReport> reports_;
  mutable std::atomic<std::size_t> checks_{0};
};

}  // namespace utx::graph::testing
