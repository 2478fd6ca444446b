#pragma once
// Builds the HTML report of a finished run from what it left on disk (run.json, the tiles' OBJ,
// atlas pages and face sidecars), so it can be redrawn at any time: `utexgen report`.

#include <filesystem>
#include <string>

#include "scene/scene.h"

namespace utx::report {

struct FolderReportOptions {
  std::filesystem::path baseline;    // another run of the same scene, shown beside this one at borders
  std::string baseline_label = "baseline";
  int picture_size = 512;            // longer side of the per-tile pictures, pixels
};

// Writes RUN/report/index.html and its pictures. Throws std::runtime_error when run.json is missing.
void write_run_folder_report(const std::filesystem::path& run_dir, const scene::Scene& scene,
                             const FolderReportOptions& options);

}  // namespace utx::report
