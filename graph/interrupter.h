#pragma once
// How long work reports progress and learns that it should stop: one interface for every inner
// function of a node (bake_tile, alpha_expansion, ...), implemented by NodeContext during a run and
// by no_interrupter() for callers without one (benchmarks, unit tests).

#include <stdexcept>
#include <string_view>

namespace utx::graph {

// Thrown by Interrupter::check_cancelled(); the executor treats it as "stopped", not "failed".
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

class Interrupter {
 public:
  virtual ~Interrupter() = default;
  // `fraction` in [0, 1], not decreasing within one piece of work. Callers serialise their
  // calls: an implementation need not be safe to call from several threads at once.
  virtual void progress(double fraction, std::string_view message) const = 0;
  // Throws Cancelled when the work should stop. Safe to call from any thread, concurrently.
  virtual void check_cancelled() const = 0;
};

// Reports nowhere and never cancels.
const Interrupter& no_interrupter();

}  // namespace utx::graph
