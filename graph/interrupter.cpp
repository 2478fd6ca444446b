#include "graph/interrupter.h"

namespace utx::graph {
namespace {

class NoInterrupter final : public Interrupter {
 public:
  void progress(double, std::string_view) const override {}
  void check_cancelled() const override {}
};

}  // namespace

const Interrupter& no_interrupter() {
  static const NoInterrupter instance;
  return instance;
}

}  // namespace utx::graph
