// scene.json: every input either yields a description or throws SceneError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene/scene.h"
#include "scene/scene_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)utx::scene::parse_scene_json(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz/scene.json");
  } catch (const utx::scene::SceneError&) {
  }
  return 0;
}
