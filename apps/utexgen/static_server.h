#pragma once
// The HTTP/1.1 server of `utexgen view`: GET and HEAD of the regular files below one folder
// (served_file.h says which), on 127.0.0.1 only, for requests whose Host is that address or
// localhost with the bound port (so a page of another site cannot reach it through DNS rebinding).
// Built on Boost.Beast and Asio: every connection is asynchronous on a few threads, so a slow or
// silent client holds a socket, not a thread; each request's header has a deadline, each chunk of
// a response a stall limit; files are sent in chunks as they are read, never held whole.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace utx::app {

class StaticServer {
 public:
  // Binds 127.0.0.1:port (0: any free port). Throws std::runtime_error when it cannot, or when
  // `root` is not a folder.
  StaticServer(const std::filesystem::path& root, std::uint16_t port);
  ~StaticServer();
  StaticServer(const StaticServer&) = delete;
  StaticServer& operator=(const StaticServer&) = delete;

  std::uint16_t port() const;
  // Serves until `stop` rises (looked at every 50 ms), then drops every connection and returns.
  // Call it once.
  void serve(const std::atomic<bool>& stop);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The Content-Type of a served file, by extension.
std::string content_type(const std::filesystem::path& file);

}  // namespace utx::app
