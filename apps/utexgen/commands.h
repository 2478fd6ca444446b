#pragma once
// Each group of subcommands lives in its own file and registers itself on the CLI11 app. A
// command's callback stores its exit status in `status`: 0 success, 2 invalid input or usage,
// 1 failure while running.

namespace CLI {
class App;
}

namespace utx::app {

struct CommandStatus {
  int exit_code = 0;
};

void add_graph_commands(CLI::App& app, CommandStatus& status);  // nodes, inspect, validate, dot
void add_run_command(CLI::App& app, CommandStatus& status);     // run
void add_scene_commands(CLI::App& app, CommandStatus& status);  // tile, info
void add_synth_command(CLI::App& app, CommandStatus& status);   // synth
void add_eval_command(CLI::App& app, CommandStatus& status);    // eval
void add_report_command(CLI::App& app, CommandStatus& status);  // report
void add_view_command(CLI::App& app, CommandStatus& status);    // view

}  // namespace utx::app
