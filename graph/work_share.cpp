#include "graph/work_share.h"

namespace utx::graph {

void WorkShare::split(const std::string&, std::size_t count, const std::function<void(std::size_t)>& item) {
  for (std::size_t i = 0; i < count; ++i) item(i);
}

void WorkShare::on_first_rank(const std::string&, const std::function<void()>& produce) { produce(); }

WorkShare& single_process_share() {
  static WorkShare share;
  return share;
}

}  // namespace utx::graph
