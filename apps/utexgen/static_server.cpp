#include "apps/utexgen/static_server.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/optional.hpp>

#include "apps/utexgen/served_file.h"

namespace utx::app {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

// A request's header must be complete this long after its connection opened or the previous
// response went out: a browser sends it at once; a silent or trickling client is dropped.
constexpr auto kRequestDeadline = std::chrono::seconds(10);
// A client that takes nothing of a response for this long is dropped.
constexpr auto kWriteStallLimit = std::chrono::seconds(30);
// How long a closing connection's further input is read and dropped.
constexpr auto kLingerLimit = std::chrono::seconds(2);
// Connections held at once (each a socket and, while a file goes out, its descriptor); further
// ones wait in the listen queue until one closes.
constexpr std::size_t kMaxConnections = 256;
constexpr std::uint32_t kHeaderLimit = 16 * 1024;
constexpr auto kStopPoll = std::chrono::milliseconds(50);
// The pause before accepting again when the process has no file descriptor left.
constexpr auto kAcceptRetry = std::chrono::milliseconds(100);
constexpr unsigned kMaxThreads = 4;

// Whether a Host header names this server: 127.0.0.1 or localhost with the bound port (or
// without one when it is 80). Anything else is a name that merely resolved here.
bool is_own_host(std::string_view host, std::uint16_t port) {
  const std::string suffix = ":" + std::to_string(port);
  if (host.size() > suffix.size() && host.substr(host.size() - suffix.size()) == suffix)
    host.remove_suffix(suffix.size());
  else if (port != 80)
    return false;
  if (host == "127.0.0.1") return true;
  const std::string_view localhost = "localhost";
  return host.size() == localhost.size() &&
         std::equal(host.begin(), host.end(), localhost.begin(),
                    [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; });
}

bool out_of_descriptors(const beast::error_code& ec) {
  return ec.category() == boost::system::system_category() &&
         (ec.value() == EMFILE || ec.value() == ENFILE || ec.value() == ENOBUFS || ec.value() == ENOMEM);
}

std::string_view std_view(beast::string_view s) { return {s.data(), s.size()}; }

// A Beast body that sends an open file in chunks as the socket takes them: one buffer per response
// being sent, whatever the file's size. (Beast's own file_body reads 4 KiB at a time, each chunk
// a round of the event loop.)
struct FileChunksBody {
  static constexpr std::size_t kChunk = 64 * 1024;
  using value_type = ServedFile;
  static std::uint64_t size(const value_type& file) { return file.size; }

  class writer {
   public:
    using const_buffers_type = net::const_buffer;
    template <bool is_request, class Fields>
    writer(const http::header<is_request, Fields>&, const value_type& file) : file_(file) {}
    void init(beast::error_code& ec) { ec = {}; }
    boost::optional<std::pair<const_buffers_type, bool>> get(beast::error_code& ec) {
      ec = {};
      const std::uint64_t left = file_.size - offset_;
      if (left == 0) return boost::none;
      const std::size_t amount = static_cast<std::size_t>(std::min<std::uint64_t>(left, kChunk));
      ssize_t n;
      do n = ::pread(file_.fd(), buffer_.data(), amount, static_cast<off_t>(offset_));
      while (n < 0 && errno == EINTR);
      if (n < 0) {
        ec.assign(errno, boost::system::system_category());
        return boost::none;
      }
      if (n == 0) {  // the file was cut short while being sent
        ec = http::error::short_read;
        return boost::none;
      }
      offset_ += static_cast<std::uint64_t>(n);
      return std::make_pair(net::const_buffer(buffer_.data(), static_cast<std::size_t>(n)), offset_ < file_.size);
    }

   private:
    const value_type& file_;
    std::uint64_t offset_ = 0;
    std::vector<char> buffer_ = std::vector<char>(kChunk);
  };
};

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(net::io_context& io, std::filesystem::path root, std::uint16_t port)
      : io_(io), acceptor_(net::make_strand(io)), retry_(acceptor_.get_executor()), root_(std::move(root)) {
    const tcp::endpoint endpoint(net::ip::address_v4::loopback(), port);
    acceptor_.open(endpoint.protocol());
    acceptor_.set_option(net::socket_base::reuse_address(true));
    acceptor_.bind(endpoint);
    acceptor_.listen(net::socket_base::max_listen_connections);
    port_ = acceptor_.local_endpoint().port();
  }

  const std::filesystem::path& root() const { return root_; }
  std::uint16_t port() const { return port_; }
  auto executor() { return acceptor_.get_executor(); }

  void accept() {
    acceptor_.async_accept(net::make_strand(io_), beast::bind_front_handler(&Listener::on_accept, shared_from_this()));
  }

  void session_ended() {
    bool resume = false;
    {
      std::lock_guard lock(mutex_);
      --open_;
      resume = std::exchange(paused_, false) && !stopping_;
    }
    if (resume) net::post(acceptor_.get_executor(), [self = shared_from_this()] { self->accept(); });
  }

  // After this no session asks for more accepting (the io_context is about to stop).
  void stop() {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }

 private:
  void on_accept(beast::error_code ec, tcp::socket socket);

  net::io_context& io_;
  tcp::acceptor acceptor_;
  net::steady_timer retry_;
  std::filesystem::path root_;
  std::uint16_t port_ = 0;
  std::mutex mutex_;
  std::size_t open_ = 0;
  bool paused_ = false;
  bool stopping_ = false;
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket&& socket, std::shared_ptr<Listener> listener)
      : stream_(std::move(socket)), listener_(std::move(listener)) {}
  ~Session() { listener_->session_ended(); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void start() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read_request(); });
  }

 private:
  void read_request() {
    parser_.emplace();
    parser_->header_limit(kHeaderLimit);
    stream_.expires_after(kRequestDeadline);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream) return close_after_sending();
    if (ec) {
      // A malformed request gets its answer; a timeout or a vanished client ends the session.
      static const auto& http_errors = make_error_code(http::error::bad_target).category();
      if (ec.category() == http_errors) send_text(400, "malformed request: " + ec.message(), 11, false, false);
      return;
    }
    answer(parser_->get());
  }

  void answer(const http::request<http::empty_body>& request) {
    const bool keep_alive = request.keep_alive();
    const unsigned version = request.version();
    const bool head = request.method() == http::verb::head;
    if (request.method() != http::verb::get && !head)
      return send_text(405, "GET or HEAD only", version, keep_alive, false);
    if (request.count(http::field::host) != 1)
      return send_text(400, "the request needs one Host header", version, keep_alive, head);
    if (!is_own_host(std_view(request[http::field::host]), listener_->port()))
      return send_text(421, "this server answers to 127.0.0.1:" + std::to_string(listener_->port()) +
                                " and localhost:" + std::to_string(listener_->port()) + " only",
                       version, keep_alive, head);
    ServedFile file = open_served_file(listener_->root(), std_view(request.target()));
    if (file.status != 200) return send_text(file.status, file.message, version, keep_alive, head);
    const std::string type = content_type(file.path);
    if (head) {
      http::response<http::empty_body> response{http::status::ok, version};
      set_common_fields(response, type, keep_alive);
      response.content_length(file.size);
      return send(std::move(response));
    }
    http::response<FileChunksBody> response{http::status::ok, version};
    set_common_fields(response, type, keep_alive);
    response.body() = std::move(file);
    response.prepare_payload();
    send(std::move(response));
  }

  template <class Response>
  static void set_common_fields(Response& response, const std::string& type, bool keep_alive) {
    response.set(http::field::content_type, type);
    response.set(http::field::cache_control, "no-cache");
    response.keep_alive(keep_alive);
  }

  void send_text(int status, const std::string& text, unsigned version, bool keep_alive, bool head) {
    http::response<http::string_body> response{static_cast<http::status>(status), version};
    set_common_fields(response, "text/plain; charset=utf-8", keep_alive);
    if (status == 405) response.set(http::field::allow, "GET, HEAD");
    response.body() = text + "\n";
    response.prepare_payload();
    if (head) response.body().clear();  // the length stays that of the body a GET would get
    send(std::move(response));
  }

  template <class Body>
  void send(http::response<Body>&& response) {
    auto message = std::make_shared<http::response<Body>>(std::move(response));
    write_next(message, std::make_shared<http::response_serializer<Body>>(*message));
  }

  // One chunk at a time, each with its own stall limit: a large file to a slow but reading client
  // goes through, a client that stops reading is dropped.
  template <class Body>
  void write_next(std::shared_ptr<http::response<Body>> message, std::shared_ptr<http::response_serializer<Body>> serializer) {
    stream_.expires_after(kWriteStallLimit);
    http::response_serializer<Body>& chunks = *serializer;
    http::async_write_some(stream_, chunks,
                           [self = shared_from_this(), message = std::move(message),
                            serializer = std::move(serializer)](beast::error_code ec, std::size_t) mutable {
                             if (ec) return;  // the client went away or stalled
                             if (!serializer->is_done()) return self->write_next(std::move(message), std::move(serializer));
                             if (!message->keep_alive()) return self->close_after_sending();
                             self->read_request();
                           });
  }

  // Closing with unread input would reset the connection, and a reset can destroy the response
  // before the client has read it: so the sending side is shut first and what still arrives is
  // read and dropped until the client closes (or the linger limit passes).
  void close_after_sending() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.expires_after(kLingerLimit);
    drain();
  }

  void drain() {
    stream_.async_read_some(net::buffer(drained_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (!ec) self->drain();
    });
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::empty_body>> parser_;
  std::shared_ptr<Listener> listener_;
  std::array<char, 4096> drained_;
};

void Listener::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted) return;
  if (ec) {
    if (!out_of_descriptors(ec)) return accept();  // e.g. a connection reset before it was accepted
    retry_.expires_after(kAcceptRetry);
    retry_.async_wait([self = shared_from_this()](beast::error_code wait_ec) {
      if (!wait_ec) self->accept();
    });
    return;
  }
  bool more = false;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    ++open_;
    more = open_ < kMaxConnections;
    paused_ = !more;
  }
  std::make_shared<Session>(std::move(socket), shared_from_this())->start();
  if (more) accept();
}

void run_until_stopped(net::io_context& io) {
  for (;;) {
    try {
      io.run();
      return;
    } catch (const std::exception& e) {
      std::cerr << "utexgen view: " << e.what() << "\n";
    }
  }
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

struct StaticServer::State {
  net::io_context io;
  std::shared_ptr<Listener> listener;
};

StaticServer::StaticServer(const std::filesystem::path& root, std::uint16_t port) : state_(std::make_unique<State>()) {
  std::error_code ec;
  std::filesystem::path canonical_root = std::filesystem::canonical(root, ec);
  if (ec || !std::filesystem::is_directory(canonical_root, ec))
    throw std::runtime_error("cannot serve '" + root.string() + "': not a folder");
  try {
    state_->listener = std::make_shared<Listener>(state_->io, std::move(canonical_root), port);
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + e.code().message());
  }
}

StaticServer::~StaticServer() = default;

std::uint16_t StaticServer::port() const { return state_->listener->port(); }

void StaticServer::serve(const std::atomic<bool>& stop) {
  State& s = *state_;
  net::post(s.listener->executor(), [listener = s.listener] { listener->accept(); });
  net::steady_timer watch(s.io);
  std::function<void(beast::error_code)> look = [&](beast::error_code) {
    if (stop.load()) {
      s.listener->stop();
      s.io.stop();  // the connections still open are dropped with the io_context
      return;
    }
    watch.expires_after(kStopPoll);
    watch.async_wait(look);
  };
  look({});
  const unsigned threads = std::clamp(std::thread::hardware_concurrency(), 1u, kMaxThreads);
  std::vector<std::thread> helpers;
  for (unsigned i = 1; i < threads; ++i) helpers.emplace_back([&s] { run_until_stopped(s.io); });
  run_until_stopped(s.io);
  for (auto& t : helpers) t.join();
}

}  // namespace utx::app
