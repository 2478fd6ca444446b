// A COLMAP model, text or binary (UTEXGEN_FUZZ_COLMAP_BINARY): the input is the cameras file, a
// separator line, then the images file (fuzz/make_seeds.py writes the seeds). Every problem ends
// up in the list, nothing is thrown. points3D is not read by utexgen, so it is not fuzzed.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "scene/colmap.h"

namespace {
constexpr std::string_view kSeparator = "\n--- images ---\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find(kSeparator);
  const std::string_view cameras_part = input.substr(0, split);
  const std::string_view images_part =
      split == std::string_view::npos ? std::string_view{} : input.substr(split + kSeparator.size());
  std::istringstream cameras{std::string(cameras_part)};
  std::istringstream images{std::string(images_part)};
  std::vector<std::string> problems;
#if UTEXGEN_FUZZ_COLMAP_BINARY
  const auto encoding = utx::scene::ColmapEncoding::Binary;
#else
  const auto encoding = utx::scene::ColmapEncoding::Text;
#endif
  (void)utx::scene::read_colmap_streams(encoding, cameras, "cameras", images, "images", "photos", problems);
  return 0;
}
