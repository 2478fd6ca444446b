#pragma once
// The checks of one node instance against its descriptor, shared by the pipeline validator,
// NodeHarness and the executor: a node is held to the same rules, with the same diagnostics,
// whether it runs in a pipeline or alone in a test.

#include <map>
#include <set>
#include <string>

#include "graph/diagnostics.h"
#include "graph/edit_distance.h"
#include "graph/node.h"

namespace utx::graph {

// A parameter value as written, and where (a JSON pointer, "--set NODE.PARAM", "param NAME").
struct GivenParam {
  nlohmann::json value;
  std::string location;
};

// The descriptor's defaults, replaced by every given value that fits its spec. An undeclared name
// is reported as UnknownParameter (with a did-you-mean), a value that does not fit as
// InvalidParameter, each at its location.
Params resolve_params(const NodeDescriptor& descriptor, const std::map<std::string, GivenParam>& given,
                      SuggestionBudget& suggestions, Diagnostics& diagnostics);

// The declared input `port`, or null after reporting UnknownPort at `location`.
const PortSpec* find_input_port(const NodeDescriptor& descriptor, const std::string& port, const std::string& location,
                                SuggestionBudget& suggestions, Diagnostics& diagnostics);

// UnconnectedInput at `location` for every required input that `connected` lacks.
void check_required_inputs(const NodeDescriptor& descriptor, const std::set<std::string>& connected,
                           const std::string& location, Diagnostics& diagnostics);

// After process(): MissingOutput (at "output NAME") for every declared output left unset, empty,
// or set to another packet type.
void check_outputs(const NodeDescriptor& descriptor, const std::map<std::string, Packet>& outputs,
                   Diagnostics& diagnostics);

}  // namespace utx::graph
