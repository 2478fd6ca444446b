#pragma once
// DecodePhotos' ports (graph/port.h): its type's declaration and every implementation read and
// write through these.

#include "graph/port.h"
#include "nodes/common/run_inputs.h"

namespace utx::nodes::ports::decode_photos {

inline constexpr graph::Input<SceneContext> kSceneIn{"scene", "the scene: its views' photos"};
inline constexpr graph::Output<SceneContext> kScene{
    "scene", "the same scene, whose image store reads the decoded copies (same pixels, read faster)"};

}  // namespace utx::nodes::ports::decode_photos
