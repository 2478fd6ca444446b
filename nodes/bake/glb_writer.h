#pragma once
// Binary glTF 2.0 (.glb) of a textured tile, written here rather than through tinygltf so the
// page PNGs stream from disk into the binary chunk without being decoded or copied into a model
// object (the tests read the file back with tinygltf). One mesh, one primitive per material:
// POSITION, NORMAL, TEXCOORD_0 (glTF's v-down: texel centre (i + 0.5, j + 0.5) of a W x H page is
// ((i + 0.5) / W, (j + 0.5) / H)) and uint32 indices; pages embedded as PNG buffer views.

#include <filesystem>

#include "nodes/bake/tile_layout.h"

namespace utx::nodes::bake {

// page_dir holds the pages named by layout.page_file(); throws std::runtime_error naming the file.
void write_glb(const TileLayout& layout, const std::filesystem::path& page_dir, const std::filesystem::path& path);

}  // namespace utx::nodes::bake
