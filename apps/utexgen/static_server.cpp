#include "apps/utexgen/static_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace utx::app {
namespace {

constexpr int kMaxConnections = 64;

void send_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      return;  // the client went away
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void respond(int fd, int code, const char* reason, const std::string& type, const std::string& body, bool head) {
  std::ostringstream h;
  h << "HTTP/1.1 " << code << " " << reason << "\r\nContent-Type: " << type << "\r\nContent-Length: " << body.size()
    << "\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n";
  const std::string header = h.str();
  send_all(fd, header.data(), header.size());
  if (!head) send_all(fd, body.data(), body.size());
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The request target's path, percent-decoded; empty when malformed.
std::string decoded_path(const std::string& target) {
  const std::string raw = target.substr(0, target.find_first_of("?#"));
  std::string out;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != '%') {
      out += raw[i];
      continue;
    }
    if (i + 2 >= raw.size() || hex_digit(raw[i + 1]) < 0 || hex_digit(raw[i + 2]) < 0) return {};
    const char c = static_cast<char>(hex_digit(raw[i + 1]) * 16 + hex_digit(raw[i + 2]));
    if (c == '\0') return {};
    out += c;
    i += 2;
  }
  return out;
}

}  // namespace

std::string content_type(const std::filesystem::path& file) {
  static const std::map<std::string, std::string> types = {
      {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
      {".json", "application/json"},         {".glb", "model/gltf-binary"},
      {".png", "image/png"},                 {".jpg", "image/jpeg"},
      {".css", "text/css"},                  {".txt", "text/plain; charset=utf-8"}};
  const auto it = types.find(file.extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

StaticServer::StaticServer(std::filesystem::path root, std::uint16_t port) : root_(std::move(root)) {
  listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener_ < 0) throw std::runtime_error(std::string("cannot open a socket: ") + std::strerror(errno));
  const int yes = 1;
  ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(port);
  if (::bind(listener_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 || ::listen(listener_, 16) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listener_);
    throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  socklen_t length = sizeof address;
  ::getsockname(listener_, reinterpret_cast<sockaddr*>(&address), &length);
  port_ = ntohs(address.sin_port);
}

StaticServer::~StaticServer() {
  if (listener_ >= 0) ::close(listener_);
}

void StaticServer::serve(const std::atomic<bool>& stop) {
  // One thread per connection: browsers open connections ahead of time and may send nothing on
  // them, which must not hold up the requests on the others.
  std::vector<std::thread> connections;
  std::atomic<int> open{0};
  while (!stop.load()) {
    pollfd p{listener_, POLLIN, 0};
    const int ready = ::poll(&p, 1, 200);
    if (ready <= 0) continue;
    const int client = ::accept(listener_, nullptr, nullptr);
    if (client < 0) continue;
    if (open.load() >= kMaxConnections) {
      ::close(client);
      continue;
    }
    timeval timeout{5, 0};
    ::setsockopt(client, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    ++open;
    connections.emplace_back([this, client, &open] {
      handle(client);
      ::close(client);
      --open;
    });
  }
  for (auto& t : connections) t.join();
}

void StaticServer::handle(int client) const {
  std::string request;
  char buffer[4096];
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 65536) {
    const ssize_t n = ::recv(client, buffer, sizeof buffer, 0);
    if (n <= 0) return;
    request.append(buffer, static_cast<std::size_t>(n));
  }
  std::istringstream line(request.substr(0, request.find("\r\n")));
  std::string method, target, version;
  line >> method >> target >> version;
  const bool head = method == "HEAD";
  if (method != "GET" && !head) return respond(client, 405, "Method Not Allowed", "text/plain", "GET or HEAD only\n", false);
  const std::string path = decoded_path(target);
  if (path.empty() || path[0] != '/') return respond(client, 400, "Bad Request", "text/plain", "bad request target\n", head);
  std::filesystem::path relative = std::filesystem::path(path.substr(1)).lexically_normal();
  if (relative.empty() || relative == ".") relative = "viewer/index.html";
  for (const auto& part : relative)
    if (part == "..") return respond(client, 403, "Forbidden", "text/plain", "outside the served folder\n", head);
  std::filesystem::path file = root_ / relative;
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) file /= "index.html";
  if (!std::filesystem::is_regular_file(file, ec))
    return respond(client, 404, "Not Found", "text/plain", relative.generic_string() + ": not found\n", head);
  std::ifstream in(file, std::ios::binary);
  std::ostringstream body;
  body << in.rdbuf();
  if (!in && !in.eof()) return respond(client, 500, "Internal Server Error", "text/plain", "cannot read the file\n", head);
  respond(client, 200, "OK", content_type(file), body.str(), head);
}

}  // namespace utx::app
