#include "graph/node.h"

#include <utility>

namespace utx::graph {

bool NodeContext::has_input(std::string_view port) const {
  auto it = inputs_.find(std::string(port));
  return it != inputs_.end() && !it->second.empty();
}

const Packet& NodeContext::input(std::string_view port) const {
  auto it = inputs_.find(std::string(port));
  if (it == inputs_.end())
    throw std::out_of_range("node '" + node_name_ + "': input port '" + std::string(port) + "' is not connected");
  return it->second;
}

Packet& NodeContext::input_to_take(std::string_view port) {
  return const_cast<Packet&>(std::as_const(*this).input(port));  // inputs_ itself is not const
}

void NodeContext::progress(double fraction, std::string_view message) const {
  if (!progress_) return;
  progress_(ProgressEvent{node_name_, tile_id_, fraction, std::string(message)});
}

}  // namespace utx::graph
