#pragma once
// `utexgen view OUT --port 0` as a child process, for the tests of the viewer's server: started,
// its port read from the address it prints, stopped by a signal, its memory and threads read from
// /proc. Its end is seen as the end of its standard output, so nothing here sleeps.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace utx::test {

class ViewProcess {
 public:
  // Throws std::runtime_error when the server does not print its address.
  explicit ViewProcess(const std::filesystem::path& out);
  ~ViewProcess();  // kills it if it still runs
  ViewProcess(const ViewProcess&) = delete;
  ViewProcess& operator=(const ViewProcess&) = delete;

  std::uint16_t port() const { return port_; }
  std::string host() const { return "127.0.0.1:" + std::to_string(port_); }

  // Sends `signal`; the exit code (128 + signal when killed by one) once the process has ended
  // within `bound`, nullopt while it still runs.
  std::optional<int> stop(int signal, std::chrono::milliseconds bound);

  // A number of /proc/PID/status ("VmHWM", "VmRSS" in kB, "Threads"); -1 when absent.
  long status_field(const std::string& name) const;

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::uint16_t port_ = 0;
  bool ended_ = false;
};

}  // namespace utx::test
