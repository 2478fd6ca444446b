#pragma once
// Level 0's pages as the tileset stores them: the tile's PNG pages (Bake's default) re-encoded as
// JPEG. Before encoding, the texels no face covers (beyond Bake's padding around them) are filled
// from the covered ones (nodes/common/page_background.h), as Bake does for its own JPEG pages: a
// chart's edge against the black background would ring into the chart. Each page is decoded once;
// the next coarser level is made from the same pixels, halved (LodMesh::halved_pages).

#include "nodes/tileset/lod_mesh.h"

namespace utx::nodes::tileset {

// `jpeg_quality` 0 keeps the pages as they are; a page already JPEG is always kept (encoding it
// again would only add loss). With `halve`, sets mesh.halved_pages for every page. Throws
// std::runtime_error when a page cannot be decoded or encoded.
void encode_level0_pages(LodMesh& mesh, int jpeg_quality, JpegChroma chroma, bool halve);

}  // namespace utx::nodes::tileset
