#include "eval/json_file.h"

#include <fstream>

#include "eval/textured_mesh.h"

namespace utx::eval {

nlohmann::json read_json_file(const std::filesystem::path& path, const std::string& missing_hint) {
  std::ifstream in(path);
  if (!in) throw ResultError(path.string() + ": cannot open" + (missing_hint.empty() ? "" : " (" + missing_hint + ")"));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ResultError(path.string() + ": " + e.what());
  }
}

}  // namespace utx::eval
