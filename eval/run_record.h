#pragma once
// What a result folder's run.json says about the run that wrote it: which tiles it finished and
// which photos it held out. eval scores only what a utexgen run recorded, and a folder that looks
// like one but has no record (a run killed before it wrote run.json) is refused, so a staging
// folder or a half-written tile is never taken for a result.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace utx::eval {

struct RunRecord {
  std::vector<std::string> finished_tiles;  // recorded as done or skipped, in the record's order
  std::vector<std::string> held_out_views;  // as `run --holdout` left them out; empty: none
};

// folder/run.json read; nullopt when the folder has no run.json and is not laid out as a utexgen
// output (another tool's result). Throws ResultError for a run.json that is not a run record, and
// for a utexgen output folder (tiles/ beside global/ or records/) without one.
std::optional<RunRecord> read_run_record(const std::filesystem::path& folder);

// Throws ResultError unless the photos eval holds out (`held`, from --holdout/--holdout-fold) are
// those the run left out: a photo the run saw would score its own input, and one the run left out
// but eval does not score is a fold scored by the wrong photos.
void check_held_out_views(const std::filesystem::path& folder, const RunRecord& record,
                          const std::vector<std::string>& held);

}  // namespace utx::eval
