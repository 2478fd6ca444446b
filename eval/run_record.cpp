#include "eval/run_record.h"

#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>

#include "eval/textured_mesh.h"

namespace utx::eval {
namespace fs = std::filesystem;

namespace {

std::string listed(const std::vector<std::string>& names) {
  std::string text;
  constexpr std::size_t kShown = 6;
  for (std::size_t i = 0; i < names.size() && i < kShown; ++i) text += (i ? ", " : "") + names[i];
  if (names.size() > kShown) text += ", ... (" + std::to_string(names.size()) + " in all)";
  return names.empty() ? "none" : text;
}

}  // namespace

std::optional<RunRecord> read_run_record(const fs::path& folder) {
  const fs::path run_json = folder / "run.json";
  std::error_code ec;
  if (!fs::exists(run_json, ec)) {
    const bool utexgen_layout =
        fs::is_directory(folder / "tiles", ec) && (fs::is_directory(folder / "global", ec) || fs::is_directory(folder / "records", ec));
    if (utexgen_layout)
      throw ResultError(folder.string() + " is a utexgen output folder without run.json: its run did not finish (or " +
                        "run.json was removed), so which tiles are results is not known; run it again, then score it");
    return std::nullopt;
  }
  std::ifstream in(run_json);
  const nlohmann::json run = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!run.is_object() || !run.contains("tiles") || !run["tiles"].is_array())
    throw ResultError(run_json.string() + ": not a run record (expected an object with a \"tiles\" list)");
  RunRecord record;
  for (const auto& t : run["tiles"]) {
    if (!t.is_object()) continue;
    const std::string status = t.value("status", std::string());
    if (t.value("tile", nlohmann::json()).is_string() && (status == "done" || status == "skipped"))
      record.finished_tiles.push_back(t["tile"].get<std::string>());
  }
  if (run.contains("held_out_views") && run["held_out_views"].is_array())
    for (const auto& v : run["held_out_views"])
      if (v.is_string()) record.held_out_views.push_back(v.get<std::string>());
  return record;
}

void check_held_out_views(const fs::path& folder, const RunRecord& record, const std::vector<std::string>& held) {
  std::vector<std::string> run_held = record.held_out_views, eval_held = held;
  std::sort(run_held.begin(), run_held.end());
  std::sort(eval_held.begin(), eval_held.end());
  if (run_held == eval_held) return;
  std::vector<std::string> seen_by_run, not_scored;
  std::set_difference(eval_held.begin(), eval_held.end(), run_held.begin(), run_held.end(), std::back_inserter(seen_by_run));
  std::set_difference(run_held.begin(), run_held.end(), eval_held.begin(), eval_held.end(), std::back_inserter(not_scored));
  std::string why = (folder / "run.json").string() + ": the run held out " + listed(record.held_out_views) +
                    ", not the photos these --holdout options score";
  if (!seen_by_run.empty()) why += "; the run saw " + listed(seen_by_run);
  if (!not_scored.empty()) why += "; left out by the run but not scored: " + listed(not_scored);
  throw ResultError(why + " (score with the run's own --holdout and --holdout-fold)");
}

}  // namespace utx::eval
