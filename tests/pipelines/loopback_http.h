#pragma once
// A plain HTTP/1.1 client on raw loopback sockets, for the tests of `utexgen view`: requests are
// written byte for byte as given (so malformed and hostile ones can be sent) and replies are read
// under a liveness bound, so a server that never answers fails the test instead of hanging it.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>

namespace utx::test {

// Far above any answer's delay on a working server, even under a sanitizer.
constexpr std::chrono::milliseconds kReplyBound{30000};

// A TCP connection to 127.0.0.1:port. Closed with a reset (SO_LINGER 0), so that thousands of
// them leave no TIME_WAIT behind to exhaust the ephemeral ports.
class Connection {
 public:
  explicit Connection(std::uint16_t port);  // throws std::runtime_error when it cannot connect
  ~Connection();
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&&) = delete;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Writes all of `bytes`; false once the peer is gone.
  bool send(std::string_view bytes);
  // Up to `size` bytes received within `bound` (appended to `out`); false at end of stream, reset
  // or when nothing arrived in time.
  bool receive(std::string& out, std::size_t size, std::chrono::milliseconds bound);
  // Whether the server closed or reset the connection within `bound` (what it sent is discarded).
  bool closed_by_peer(std::chrono::milliseconds bound);
  std::string& pending() { return pending_; }  // received but not yet consumed
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  std::string pending_;
};

struct Reply {
  bool complete = false;  // status line, header and the body its Content-Length announces
  int status = 0;
  std::map<std::string, std::string> headers;  // names in lower case
  std::string body;                            // empty when a body sink took it
  std::uint64_t body_size = 0;
  std::string header(const std::string& name) const;
};

// Receives each piece of a body as it arrives (the reply then holds no body).
using BodySink = std::function<void(std::string_view piece)>;

// Reads one response (`head`: the answer to a HEAD request, which has no body).
Reply read_reply(Connection& connection, bool head = false, const BodySink& sink = {},
                 std::chrono::milliseconds bound = kReplyBound);

// "METHOD TARGET HTTP/1.1" with Host and, unless `keep_alive`, Connection: close.
std::string request_text(std::string_view target, std::string_view host, bool keep_alive = false,
                         std::string_view method = "GET");

// `request` on a fresh connection, and its reply.
Reply exchange(std::uint16_t port, std::string_view request, bool head = false);

}  // namespace utx::test
