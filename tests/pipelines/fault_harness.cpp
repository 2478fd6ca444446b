#include "tests/pipelines/fault_harness.h"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>


namespace utx::test {
namespace fs = std::filesystem;

fs::path utexgen_binary() { return fs::path(UTEXGEN_BINARY_DIR) / "bin" / "utexgen"; }

bool running_as_root() { return ::geteuid() == 0; }

bool can_mount_tmpfs() {
  if (!running_as_root()) return false;
  const int rc = std::system("unshare -m --propagation private sh -c 'mount -t tmpfs -o size=64k tmpfs /mnt' >/dev/null 2>&1");
  return WIFEXITED(rc) && WEXITSTATUS(rc) == 0;
}

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

Outcome run_utexgen(const Spawn& spawn) {
  int pipe_fds[2] = {-1, -1};
  const bool piped = static_cast<bool>(spawn.on_stdout_line) || static_cast<bool>(spawn.while_stopped);
  if (piped && ::pipe(pipe_fds) != 0) return {};
  std::vector<std::string> argv_strings;
  if (spawn.mount_setup.empty()) {
    argv_strings.push_back(spawn.program.empty() ? utexgen_binary().string() : spawn.program.string());
    argv_strings.insert(argv_strings.end(), spawn.args.begin(), spawn.args.end());
  } else {
    // The full-disk case once hung for ever: a hang fails the test (exit 137) instead of hanging it.
    std::string command = spawn.mount_setup + " && exec timeout -s KILL 300 " + shell_quote(utexgen_binary().string());
    for (const auto& a : spawn.args) command += " " + shell_quote(a);
    argv_strings = {"/usr/bin/unshare", "-m", "--propagation", "private", "/bin/sh", "-c", command};
  }
  std::vector<char*> argv;
  for (auto& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid == 0) {
    const int log = ::open(spawn.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log < 0) ::_exit(120);
    ::dup2(piped ? pipe_fds[1] : log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    if (piped) {
      ::close(pipe_fds[0]);
      ::close(pipe_fds[1]);
    }
    std::signal(SIGXFSZ, SIG_IGN);
    if (spawn.file_size_limit) {
      const rlimit limit{static_cast<rlim_t>(*spawn.file_size_limit), static_cast<rlim_t>(*spawn.file_size_limit)};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    if (spawn.unprivileged && ::geteuid() == 0) {
      if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(121);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  Outcome outcome;
  if (piped) {
    ::close(pipe_fds[1]);
    FILE* in = ::fdopen(pipe_fds[0], "r");
    char* line = nullptr;
    std::size_t capacity = 0;
    ssize_t n;
    bool first = true;
    while ((n = ::getline(&line, &capacity, in)) > 0) {
      if (first && spawn.while_stopped) {
        ::kill(pid, SIGSTOP);
        spawn.while_stopped();
        ::kill(pid, SIGCONT);
      }
      first = false;
      if (spawn.on_stdout_line && spawn.on_stdout_line(std::string(line, static_cast<std::size_t>(n)))) {
        ::kill(pid, spawn.signal);
        outcome.killed_by_test = true;
        break;
      }
    }
    std::free(line);
    // Drain what is left (a signalled run may still print), so it never blocks on a full pipe.
    char sink[4096];
    while (::fread(sink, 1, sizeof sink, in) > 0) {
    }
    std::fclose(in);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  outcome.log = read_text(spawn.log);
  return outcome;
}

std::map<std::string, std::string> read_tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_text(e.path());
  return files;
}

std::string differing_files(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
  std::string names;
  const auto add = [&](const std::string& name, const char* why) { names += "\n  " + name + " (" + why + ")"; };
  for (const auto& [name, content] : a) {
    const auto other = b.find(name);
    if (other == b.end()) add(name, "only in the first");
    else if (other->second != content) add(name, "content differs");
  }
  for (const auto& [name, content] : b)
    if (!a.count(name)) add(name, "only in the second");
  return names;
}

bool is_leftover_name(const std::string& name) {
  return name.find(".tmp") != std::string::npos || name.find(".bake-") != std::string::npos || name == ".utexgen.lock";
}

std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> found;
  if (!fs::exists(dir)) return found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (is_leftover_name(e.path().filename().string())) found.push_back(fs::relative(e.path(), dir).string());
  }
  return found;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

}  // namespace utx::test
