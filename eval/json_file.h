#pragma once
// Reading the JSON files `utexgen eval` scores (truth, sidecars, motion records) with errors that
// name the file.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace utx::eval {

// Throws ResultError naming `path` when it cannot be opened (followed by `missing_hint`) or parsed.
nlohmann::json read_json_file(const std::filesystem::path& path, const std::string& missing_hint = "");

}  // namespace utx::eval
