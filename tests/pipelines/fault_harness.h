#pragma once
// Runs the `utexgen` binary under faults a user meets: a file-size limit (every write past it
// fails with EFBIG, as on a full disk), an unprivileged user (folders it may not write), a small
// full file system or a read-only one (a private mount namespace; root only), kill -9 at an event
// of its progress stream. Used by the fault tests; nothing here sleeps.

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace utx::test {

struct Spawn {
  std::vector<std::string> args;          // after the binary's name
  std::filesystem::path log;              // stderr (and stdout unless `on_stdout_line` is set)
  std::optional<long long> file_size_limit;  // RLIMIT_FSIZE in bytes; SIGXFSZ ignored
  bool unprivileged = false;              // run as nobody (only when the test runs as root)
  // Called with each stdout line; returning true sends `signal` at once (and reads no more).
  std::function<bool(const std::string& line)> on_stdout_line;
  int signal = 9;  // SIGKILL
  // Called once, at the first stdout line, while the process is stopped (SIGSTOP ... SIGCONT).
  std::function<void()> while_stopped;
  // Run inside a private mount namespace after this shell snippet (e.g. mounting a tmpfs).
  std::string mount_setup;
  std::filesystem::path program;  // empty: the utexgen binary; else e.g. mpirun (without mount_setup)
};

struct Outcome {
  int exit_code = -1;  // 128 + signal when killed
  bool killed_by_test = false;  // the signal was sent
  std::string log;     // what it printed (stderr, and stdout without a line callback)
};

std::filesystem::path utexgen_binary();
Outcome run_utexgen(const Spawn& spawn);

// Whether a private mount namespace with a tmpfs can be set up here (root with CAP_SYS_ADMIN).
bool can_mount_tmpfs();
// Whether the process can run a child as an unprivileged user (it is root).
bool running_as_root();

// Every regular file under `dir`, relative path -> content (for byte-identical comparisons).
std::map<std::string, std::string> read_tree(const std::filesystem::path& dir);
// The names whose content differs between `a` and `b`, or that only one of them has: what a
// failed comparison prints.
std::string differing_files(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b);
// Whether a file name is that of a temporary file, a staging folder or a run's lock.
bool is_leftover_name(const std::string& name);
// Paths under `dir` that are temporary files, staging folders or a lock of a finished run.
std::vector<std::string> leftovers(const std::filesystem::path& dir);

std::string read_text(const std::filesystem::path& file);
void write_text(const std::filesystem::path& file, const std::string& text);

}  // namespace utx::test
