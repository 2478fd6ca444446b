#include "tests/pipelines/view_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace utx::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Starting the binary (a sanitizer build loads slowly) takes far less than this.
constexpr std::chrono::milliseconds kStartBound{60000};

int remaining_ms(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return left > 0 ? static_cast<int>(left) : 0;
}

}  // namespace

ViewProcess::ViewProcess(const fs::path& out) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  const std::string binary = (fs::path(UTEXGEN_BINARY_DIR) / "bin" / "utexgen").string();
  std::vector<std::string> args = {binary, "view", out.string(), "--port", "0"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int spawned = ::posix_spawn(&pid_, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  stdout_fd_ = pipe_fds[0];
  if (spawned != 0) {
    ended_ = true;
    throw std::runtime_error("cannot start " + binary + ": " + std::strerror(spawned));
  }

  std::string line;
  const auto deadline = Clock::now() + kStartBound;
  while (line.find('\n') == std::string::npos) {
    pollfd p{stdout_fd_, POLLIN, 0};
    if (::poll(&p, 1, remaining_ms(deadline)) <= 0) throw std::runtime_error("utexgen view printed no address");
    char buffer[256];
    const ssize_t n = ::read(stdout_fd_, buffer, sizeof buffer);
    if (n <= 0) throw std::runtime_error("utexgen view ended before printing its address: " + line);
    line.append(buffer, static_cast<std::size_t>(n));
  }
  const std::string prefix = "http://127.0.0.1:";
  if (line.rfind(prefix, 0) != 0) throw std::runtime_error("unexpected address line: " + line);
  port_ = static_cast<std::uint16_t>(std::stoi(line.substr(prefix.size())));
}

ViewProcess::~ViewProcess() {
  if (!ended_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  if (stdout_fd_ >= 0) ::close(stdout_fd_);
}

std::optional<int> ViewProcess::stop(int signal, std::chrono::milliseconds bound) {
  ::kill(pid_, signal);
  const auto deadline = Clock::now() + bound;
  for (;;) {  // the standard output ends when the process does
    pollfd p{stdout_fd_, POLLIN, 0};
    if (::poll(&p, 1, remaining_ms(deadline)) <= 0) return std::nullopt;
    char buffer[256];
    const ssize_t n = ::read(stdout_fd_, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0 && errno != EINTR) break;
  }
  int status = 0;
  ::waitpid(pid_, &status, 0);
  ended_ = true;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

long ViewProcess::status_field(const std::string& name) const {
  std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(name + ":", 0) != 0) continue;
    std::istringstream value(line.substr(name.size() + 1));
    long number = -1;
    value >> number;
    return number;
  }
  return -1;
}

}  // namespace utx::test
