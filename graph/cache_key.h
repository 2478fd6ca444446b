#pragma once
// Cache keys: a stable 64-bit hash (core/hash.h) per node of what determines its result — type, impl,
// version, the values of parameters that affect the result (defaults included), and the keys of
// everything upstream. Run sources enter by name only: the caller combines a tile's key with the
// hashes of its input files to decide whether a rerun may skip it.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "graph/pipeline.h"

namespace utx::graph {

// Keyed by node instance name.
std::map<std::string, std::uint64_t> node_cache_keys(const Pipeline& pipeline);

// Where one input port's data comes from, for a key: a run source by name, or a node's key and port.
struct KeyedInput {
  std::string port;
  bool from_source = false;
  std::string source;        // from_source
  std::uint64_t key = 0;     // otherwise: the producing node's key
  std::string output_port;   // otherwise
};
// One node's key from its descriptor, its resolved parameters and its inputs (in port order):
// what node_cache_keys computes for each node of a pipeline, and NodeHarness for the one it runs.
std::uint64_t node_cache_key(const NodeDescriptor& descriptor, const Params& params, const std::vector<KeyedInput>& inputs);

// One key for what the tiles' results depend on: the keys of the global and per-tile nodes, in
// name order. After-tiles nodes are left out: they read the tiles' results, and changing one
// must not make every tile run again.
std::uint64_t pipeline_fingerprint(const Pipeline& pipeline);

}  // namespace utx::graph
