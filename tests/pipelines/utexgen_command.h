#pragma once
// The end-to-end tests' way to run this build's `utexgen` with a command line (stdout and stderr
// into a log) and to read back what it wrote.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

namespace utx::test {

inline const std::filesystem::path& utexgen_path() {
  static const std::filesystem::path binary = std::filesystem::path(UTEXGEN_BINARY_DIR) / "bin" / "utexgen";
  return binary;
}

// The exit status of `utexgen ARGS >LOG 2>&1`; -1 when it did not exit normally.
inline int utexgen(const std::string& args, const std::filesystem::path& log) {
  const std::string command = utexgen_path().string() + " " + args + " >" + log.string() + " 2>&1";
  const int rc = std::system(command.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline nlohmann::json read_json(const std::filesystem::path& file) { return nlohmann::json::parse(read_text(file)); }

}  // namespace utx::test
