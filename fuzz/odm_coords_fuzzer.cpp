// OpenDroneMap's coords.txt, then the UTM position it gives turned into latitude and longitude.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scene/odm_coords.h"
#include "scene/utm.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> problems;
  const auto utm = utx::scene::parse_odm_coords(std::string_view(reinterpret_cast<const char*>(data), size), "coords.txt", problems);
  if (utm) (void)utx::scene::utm_to_geodetic(*utm);
  return 0;
}
