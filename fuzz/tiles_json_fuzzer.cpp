// tiles.json: every problem ends up in the list, nothing is thrown.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scene/tiles_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> problems;
  (void)utx::scene::parse_tiles_json(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz/tiles.json",
                                     problems);
  return 0;
}
