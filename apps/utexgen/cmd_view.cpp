// `utexgen view OUT [--port N]`: serves a run's output folder on localhost so a browser can open
// its viewer (OUT/viewer/index.html, which loads OUT/3dtiles/tileset.json), and prints the address.

#include <atomic>
#include <csignal>
#include <iostream>

#include <CLI/CLI.hpp>

#include "apps/utexgen/commands.h"
#include "apps/utexgen/static_server.h"

namespace utx::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop(int) { g_stop.store(true); }

struct ViewOptions {
  std::string out;
  int port = 8040;
};

int view(const ViewOptions& options) {
  const std::filesystem::path out = options.out;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(out / "viewer" / "index.html", ec)) {
    std::cerr << "utexgen view: " << (out / "viewer" / "index.html").string()
              << " does not exist: run `utexgen run` with the Tileset node (the default pipeline has it) first\n";
    return 2;
  }
  if (!std::filesystem::is_regular_file(out / "3dtiles" / "tileset.json", ec)) {
    std::cerr << "utexgen view: " << (out / "3dtiles" / "tileset.json").string() << " does not exist\n";
    return 2;
  }
  try {
    StaticServer server(out, static_cast<std::uint16_t>(options.port));
    std::signal(SIGINT, on_stop);
    std::signal(SIGTERM, on_stop);
    std::cout << "http://127.0.0.1:" << server.port() << "/viewer/index.html" << std::endl;
    std::cerr << "utexgen view: serving " << out.string() << " on 127.0.0.1 only; Ctrl-C stops\n";
    server.serve(g_stop);
  } catch (const std::exception& e) {
    std::cerr << "utexgen view: " << e.what() << "\n";
    return 1;
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return 0;
}

}  // namespace

void add_view_command(CLI::App& app, CommandStatus& status) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand("view", "Serve a run's tileset viewer on localhost and print its address");
  cmd->add_option("out", options->out, "The run's output folder (utexgen run --out)")->required();
  cmd->add_option("--port", options->port, "TCP port on 127.0.0.1 (0: any free port)")->check(CLI::Range(0, 65535));
  cmd->callback([options, &status] { status.exit_code = view(*options); });
}

}  // namespace utx::app
