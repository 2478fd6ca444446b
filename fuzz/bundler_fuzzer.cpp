// A Bundler bundle.out, a separator line, then its image list (fuzz/make_seeds.py writes the
// seeds). Every problem ends up in the list, nothing is thrown.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scene/bundler.h"

namespace {
constexpr std::string_view kSeparator = "\n--- list ---\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find(kSeparator);
  const std::string_view bundle = input.substr(0, split);
  const std::string_view list = split == std::string_view::npos ? std::string_view{} : input.substr(split + kSeparator.size());
  std::vector<std::string> problems;
  (void)utx::scene::parse_bundler(bundle, "bundle.out", list, "list.txt", problems);
  return 0;
}
