#pragma once
// The record of a finished depth-map set (global_dir/depth/manifest.json): the fingerprint of the
// inputs and parameters it was rendered from, and what a reader needs without opening any EXR.

#include <filesystem>
#include <optional>
#include <string>

#include "nodes/common/depth_maps.h"

namespace utx::nodes {

// Written atomically, after every depth map is in place, so a crash mid-render leaves no manifest.
void write_depth_manifest(const std::filesystem::path& manifest, const std::string& fingerprint,
                          const DepthMaps& maps);

// The maps recorded in `manifest` if it exists, was written with `fingerprint` and every map file
// is present with the size recorded when it was written; nullopt otherwise (stale, missing or
// damaged: render again). A manifest of the same fingerprint whose maps do not verify sets
// `problem` (a stale one does not). Paths are resolved against the manifest's folder.
std::optional<DepthMaps> read_depth_manifest(const std::filesystem::path& manifest, const std::string& fingerprint,
                                             std::string* problem = nullptr);

}  // namespace utx::nodes
