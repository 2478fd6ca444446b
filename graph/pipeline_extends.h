#pragma once
// "extends": a pipeline file that starts from another and says only what differs. The base (a
// path relative to the extending file, itself possibly extending another) is read and merged
// under the extending file's keys:
//   - name, doc, on_error, max_tiles_in_flight: the extending file's value replaces the base's;
//   - plugins: the base's (resolved against the base's folder), then the extending file's;
//   - nodes: a node set to null is removed; a node the base lacks, or whose "type" differs from
//     the base's, is taken as written; otherwise the node is merged key by key: "impl" and "doc"
//     replace, and "params" and "inputs" are merged entry by entry, null removing an entry (a
//     parameter back to its default, a port disconnected).
// The merged document is then checked as one file; a problem of the base itself is reported at
// "/extends", naming the base file.

#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "graph/diagnostics.h"

namespace utx::graph {

// A chain deeper than this is refused: no real set of pipelines needs it, and a longer one is
// almost surely generated.
inline constexpr int kMaxExtendsDepth = 16;

// `root` with its base merged in and the "extends" key gone; `root` unchanged when it extends
// nothing. nullopt when a base cannot be read, is not a pipeline object, or the chain repeats a
// file or is deeper than kMaxExtendsDepth (each reported in `diagnostics`).
std::optional<nlohmann::json> resolve_extends(nlohmann::json root, const std::filesystem::path& base_dir,
                                              Diagnostics& diagnostics);

}  // namespace utx::graph
