#pragma once

#include "graph/registry.h"

namespace utx::nodes {

// DecodePhotos/raw_rows (default).
void register_decode_photos(graph::Registry& registry);

}  // namespace utx::nodes
