// A VisualSFM .nvm file: every problem ends up in the list, nothing is thrown.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scene/nvm.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> problems;
  (void)utx::scene::parse_nvm(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.nvm", problems);
  return 0;
}
