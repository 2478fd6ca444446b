#pragma once
// The full, untiled ground-truth mesh: a terrain height field plus closed-top building boxes.

#include "scene/mesh.h"
#include "synth/world.h"

namespace utx::synth {

scene::TriangleMesh build_truth_mesh(const World& world);

}  // namespace utx::synth
