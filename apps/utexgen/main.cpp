#include <csignal>
#include <iostream>

#include <CLI/CLI.hpp>

#include "apps/utexgen/commands.h"
#include "core/allocator_tuning.h"

#ifndef UTEXGEN_VERSION
#define UTEXGEN_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  utx::core::tune_allocator_for_large_buffers();
  CLI::App app{"utexgen: seamless texture reconstruction for tiled photogrammetry scenes"};
  app.set_version_flag("--version", std::string("utexgen ") + UTEXGEN_VERSION);
  app.require_subcommand(1);

  utx::app::CommandStatus status;
  // --- command groups (one line each) ---
  utx::app::add_run_command(app, status);
  utx::app::add_report_command(app, status);
  utx::app::add_synth_command(app, status);
  utx::app::add_scene_commands(app, status);
  utx::app::add_graph_commands(app, status);
  utx::app::add_eval_command(app, status);
  utx::app::add_view_command(app, status);
  // --- end command groups ---

  // Past a file-size limit a write then fails with EFBIG and is reported like a full disk,
  // instead of the process being killed in the middle of a file.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;  // usage errors are "invalid input"
  } catch (const std::exception& e) {
    // Commands report their own errors; this is the last guard against an abort.
    std::cerr << "utexgen: " << e.what() << "\n";
    return 1;
  }
  return status.exit_code;
}
