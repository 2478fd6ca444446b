#include "tests/pipelines/loopback_http.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace utx::test {

Connection::Connection(std::uint16_t port) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(port);
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("cannot connect to 127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  const linger reset_on_close{1, 0};
  ::setsockopt(fd_, SOL_SOCKET, SO_LINGER, &reset_on_close, sizeof reset_on_close);
}

Connection::~Connection() {
  if (fd_ >= 0) ::close(fd_);
}

Connection::Connection(Connection&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), pending_(std::move(other.pending_)) {}

bool Connection::send(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

bool Connection::receive(std::string& out, std::size_t size, std::chrono::milliseconds bound) {
  pollfd p{fd_, POLLIN, 0};
  int ready;
  do ready = ::poll(&p, 1, static_cast<int>(bound.count()));
  while (ready < 0 && errno == EINTR);
  if (ready <= 0) return false;
  const std::size_t old = out.size();
  out.resize(old + size);
  ssize_t n;
  do n = ::recv(fd_, out.data() + old, size, 0);
  while (n < 0 && errno == EINTR);
  out.resize(old + static_cast<std::size_t>(std::max<ssize_t>(n, 0)));
  return n > 0;
}

bool Connection::closed_by_peer(std::chrono::milliseconds bound) {
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(bound.count())) <= 0) return false;
    char buffer[4096];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n <= 0) return !(n < 0 && errno == EINTR);
  }
}

std::string Reply::header(const std::string& name) const {
  const auto it = headers.find(name);
  return it == headers.end() ? std::string() : it->second;
}

Reply read_reply(Connection& connection, bool head, const BodySink& sink, std::chrono::milliseconds bound) {
  Reply reply;
  std::string& data = connection.pending();
  std::size_t end;
  while ((end = data.find("\r\n\r\n")) == std::string::npos)
    if (!connection.receive(data, 65536, bound)) return reply;
  const std::string header = data.substr(0, end);
  data.erase(0, end + 4);

  std::size_t line_end = header.find("\r\n");
  const std::string status_line = header.substr(0, line_end);
  if (status_line.rfind("HTTP/1.", 0) != 0 || status_line.size() < 12) return reply;
  reply.status = std::stoi(status_line.substr(9, 3));
  while (line_end != std::string::npos) {
    const std::size_t start = line_end + 2;
    line_end = header.find("\r\n", start);
    const std::string line = header.substr(start, line_end == std::string::npos ? std::string::npos : line_end - start);
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    const std::size_t value = line.find_first_not_of(' ', colon + 1);
    reply.headers[name] = value == std::string::npos ? std::string() : line.substr(value);
  }
  if (head) {
    reply.complete = true;
    return reply;
  }
  const std::string length = reply.header("content-length");
  if (length.empty()) return reply;  // the server always sends one
  std::uint64_t left = std::stoull(length);
  const auto take = [&](std::size_t n) {
    if (sink) sink(std::string_view(data).substr(0, n));
    else reply.body.append(data, 0, n);
    data.erase(0, n);
    reply.body_size += n;
    left -= n;
  };
  for (;;) {
    take(static_cast<std::size_t>(std::min<std::uint64_t>(left, data.size())));
    if (left == 0) break;
    if (!connection.receive(data, 1 << 18, bound)) return reply;
  }
  reply.complete = true;
  return reply;
}

std::string request_text(std::string_view target, std::string_view host, bool keep_alive, std::string_view method) {
  std::string text;
  text.append(method).append(" ").append(target).append(" HTTP/1.1\r\nHost: ").append(host).append("\r\n");
  if (!keep_alive) text += "Connection: close\r\n";
  return text + "\r\n";
}

Reply exchange(std::uint16_t port, std::string_view request, bool head) {
  Connection connection(port);
  if (!connection.send(request)) return {};
  return read_reply(connection, head);
}

}  // namespace utx::test
