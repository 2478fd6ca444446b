#pragma once
// Texture patches: edge-connected faces that share one photo.
//
// A patch vertex is a *boundary* vertex when the patch does not surround it completely: one of its
// patch edges has a single face in the patch (the other side is another patch, an untextured face,
// or nothing at all — the mesh border, which includes the tile border), or it touches a face of
// another patch only at the vertex. Mesh-border vertices count because the tile border is exactly
// where the neighbouring tile's patches meet this one, and because mean-value interpolation needs
// the patch's complete boundary loops.

#include "nodes/common/labeling.h"
#include "nodes/common/texture_patches.h"
#include "scene/mesh.h"

namespace utx::nodes {

// Patches are numbered by their smallest face index; faces and vertices are sorted ascending.
// Adjustments are sized and zero. Throws std::invalid_argument when the labeling does not fit.
TexturePatches build_texture_patches(const scene::TriangleMesh& mesh, const Labeling& labeling,
                                     std::size_t num_views);

}  // namespace utx::nodes
