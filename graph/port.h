#pragma once
// Ports. A PortSpec is what the registry, validation and the docs see of a port: its name, packet
// type and doc. A node type declares its ports once as typed constants, Input<T> and Output<T>
// (`inline constexpr Input<Candidates> kCandidates{"candidates", "visible (face, view) pairs"}`):
// the type's declaration takes their spec(), and every implementation reads and writes through
// the same constants (NodeContext::in(kCandidates), out(kLabeling, ...)), so a port's name and
// type are written once and reading it as another type does not compile.

#include <string>
#include <string_view>

#include "graph/packet.h"

namespace utx::graph {

struct PortSpec {
  std::string name;
  std::string type;  // PortTypeName<T>::value
  std::string doc;
  bool optional = false;  // inputs only: may be left unconnected

  template <class T>
  static PortSpec of(std::string name, std::string doc, bool optional = false) {
    return PortSpec{std::move(name), PortTypeName<T>::value, std::move(doc), optional};
  }
};

template <class T>
struct Input {
  std::string_view name;
  std::string_view doc;
  bool optional = false;  // some implementations of the type do without it
  PortSpec spec() const { return PortSpec::of<T>(std::string(name), std::string(doc), optional); }
};

template <class T>
struct Output {
  std::string_view name;
  std::string_view doc;
  PortSpec spec() const { return PortSpec::of<T>(std::string(name), std::string(doc)); }
};

}  // namespace utx::graph
