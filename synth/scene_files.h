#pragma once
// The scene description files a synth scene shares with real ones: COLMAP text model, scene.json
// and tiles.json, written through the scene layer's writers.

#include <filesystem>
#include <vector>

#include "scene/scene.h"
#include "synth/tiling.h"

namespace utx::synth {

void write_colmap(const std::vector<scene::View>& views, const std::filesystem::path& dir);
// scene.json (photos from colmap/, images from images/) and tiles.json in `root`.
void write_scene_files(const std::filesystem::path& root, const std::vector<scene::View>& views,
                       const std::vector<TileMesh>& tiles);

}  // namespace utx::synth
