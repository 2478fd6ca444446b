#pragma once
// A minimal HTTP/1.1 file server for `utexgen view`: GET and HEAD of the files below one folder,
// on the loopback interface only, one request per connection, one thread per connection. Paths with "..", absolute paths
// and anything that is not a regular file are refused, so nothing outside the folder is served.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

namespace utx::app {

class StaticServer {
 public:
  // Binds 127.0.0.1:port (0: any free port). Throws std::runtime_error when it cannot.
  StaticServer(std::filesystem::path root, std::uint16_t port);
  ~StaticServer();
  StaticServer(const StaticServer&) = delete;
  StaticServer& operator=(const StaticServer&) = delete;

  std::uint16_t port() const { return port_; }
  // Serves until `stop` rises (checked at least every 200 ms).
  void serve(const std::atomic<bool>& stop);

 private:
  void handle(int client) const;

  std::filesystem::path root_;
  int listener_ = -1;
  std::uint16_t port_ = 0;
};

// The Content-Type of a served file, by extension.
std::string content_type(const std::filesystem::path& file);

}  // namespace utx::app
