// `utexgen view`: the server a browser opens the tileset viewer through, driven over real loopback
// sockets as a browser (or a hostile page, or a stuck client) would. Nothing here sleeps: a test
// waits for the server's answers (under a liveness bound far above their delay), never for time.

#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/pipelines/fault_harness.h"
#include "tests/pipelines/loopback_http.h"
#include "tests/pipelines/view_process.h"

namespace utx::test {
namespace {

namespace fs = std::filesystem;
using ::testing::AnyOf;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr std::uint64_t kLargeFileSize = 64ull << 20;
// Far above the time a stopping server needs; far below the seconds a stuck one would hold on.
constexpr std::chrono::milliseconds kStopBound{5000};

// The large file's bytes: a fixed pseudo-random sequence, so a byte out of place shows.
std::uint8_t large_file_byte(std::uint64_t offset) {
  std::uint64_t x = (offset >> 3) * 0x9E3779B97F4A7C15ull;
  x ^= x >> 29;
  return static_cast<std::uint8_t>(x >> (8 * (offset & 7)));
}

// Checks a body arriving in pieces against the large file, without holding it.
struct LargeFileCheck {
  std::uint64_t offset = 0;
  std::uint64_t wrong = 0;
  BodySink sink() {
    return [this](std::string_view piece) {
      for (const char c : piece)
        if (static_cast<std::uint8_t>(c) != large_file_byte(offset++)) ++wrong;
    };
  }
};

class ViewServer : public ::testing::Test {
 protected:
  static fs::path root() { return fs::temp_directory_path() / ("utexgen_view_" + std::to_string(::getpid())); }
  static fs::path out() { return root() / "out"; }
  static fs::path secret_file() { return root() / "secret.txt"; }
  static std::string secret() { return "utexgen-view-test-secret-" + std::to_string(::getpid()); }
  static std::string index_html() { return "<!doctype html><title>viewer under test</title>\n"; }
  static std::string tileset_json() { return "{\"asset\":{\"version\":\"1.1\"}}\n"; }

  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(out() / "viewer");
    fs::create_directories(out() / "3dtiles");
    fs::create_directories(out() / "tiles");
    write_text(out() / "viewer" / "index.html", index_html());
    write_text(out() / "3dtiles" / "tileset.json", tileset_json());
    write_text(secret_file(), secret());
    fs::create_symlink("../secret.txt", out() / "leak.txt");
    fs::create_symlink(root(), out() / "outside");
    fs::create_symlink("3dtiles/tileset.json", out() / "alias.json");
    fs::create_symlink("viewer", out() / "viewer_link");
    std::ofstream large(out() / "tiles" / "large.bin", std::ios::binary);
    std::string block(1 << 20, '\0');
    for (std::uint64_t start = 0; start < kLargeFileSize; start += block.size()) {
      for (std::size_t i = 0; i < block.size(); ++i) block[i] = static_cast<char>(large_file_byte(start + i));
      large.write(block.data(), static_cast<std::streamsize>(block.size()));
    }
    ASSERT_TRUE(large.good());
  }
  static void TearDownTestSuite() { fs::remove_all(root()); }

  void SetUp() override { server_ = std::make_unique<ViewProcess>(out()); }

  std::string get(std::string_view target) const { return request_text(target, server_->host()); }

  // Clients that hold connections without finishing a request: silent ones, ones that send a
  // request line by the byte (`trickle` sends each its next byte), ones that asked for the large
  // file and read none of it.
  struct SlowClients {
    std::vector<Connection> silent, trickling, not_reading;
    std::string partial;
    std::size_t sent = 0;
    void trickle() {
      if (sent == partial.size()) return;
      for (auto& c : trickling) c.send(partial.substr(sent, 1));  // a dropped one fails quietly
      ++sent;
    }
  };
  SlowClients open_slow_clients(int silent, int trickling, int not_reading) const {
    SlowClients clients;
    clients.partial = "GET /viewer/index.html HTTP/1.1\r\nHost: " + server_->host() + "\r\nX-Padding: ";
    clients.partial += std::string(400, 'x');
    for (int i = 0; i < silent; ++i) clients.silent.emplace_back(server_->port());
    for (int i = 0; i < trickling; ++i) clients.trickling.emplace_back(server_->port());
    for (int i = 0; i < not_reading; ++i) {
      Connection& c = clients.not_reading.emplace_back(server_->port());
      const int small = 4096;
      ::setsockopt(c.fd(), SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
      c.send(request_text("/tiles/large.bin", server_->host(), true));
    }
    return clients;
  }

  std::unique_ptr<ViewProcess> server_;
};

TEST_F(ViewServer, ServesTheViewerTheTilesetAndHeadWithTheirTypes) {
  const Reply root_page = exchange(server_->port(), get("/"));
  ASSERT_TRUE(root_page.complete);
  EXPECT_EQ(root_page.status, 200);
  EXPECT_EQ(root_page.body, index_html());
  EXPECT_EQ(root_page.header("content-type"), "text/html; charset=utf-8");

  const Reply with_query = exchange(server_->port(), get("/viewer/index.html?error=8&colour=tile"));
  EXPECT_EQ(with_query.status, 200);
  EXPECT_EQ(with_query.body, index_html());

  const Reply tileset = exchange(server_->port(), get("/3dtiles/tileset.json"));
  EXPECT_EQ(tileset.status, 200);
  EXPECT_EQ(tileset.body, tileset_json());
  EXPECT_EQ(tileset.header("content-type"), "application/json");

  const Reply head = exchange(server_->port(), request_text("/tiles/large.bin", server_->host(), false, "HEAD"), true);
  ASSERT_TRUE(head.complete);
  EXPECT_EQ(head.status, 200);
  EXPECT_EQ(head.header("content-length"), std::to_string(kLargeFileSize));

  // Keep-alive: several requests on one connection, each answered in turn.
  Connection connection(server_->port());
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(connection.send(request_text("/3dtiles/tileset.json", server_->host(), true)));
    const Reply again = read_reply(connection);
    ASSERT_TRUE(again.complete) << "request " << i;
    EXPECT_EQ(again.body, tileset_json());
  }

  const Reply missing = exchange(server_->port(), get("/tiles/none.glb"));
  EXPECT_EQ(missing.status, 404);
  const Reply post = exchange(server_->port(), request_text("/", server_->host(), false, "POST"));
  EXPECT_EQ(post.status, 405);
  EXPECT_EQ(post.header("allow"), "GET, HEAD");
}

TEST_F(ViewServer, RefusesTraversalInEveryEncoding) {
  const std::string absolute = secret_file().string();  // starts with '/'
  const std::string absolute_encoded = "%2f" + absolute.substr(1);
  const std::vector<std::string> targets = {
      "/../secret.txt",
      "/viewer/../../secret.txt",
      "/%2e%2e/secret.txt",
      "/%2E%2E/secret.txt",
      "/.%2e/secret.txt",
      "/%2e./secret.txt",
      "/..%2fsecret.txt",
      "/..%2Fsecret.txt",
      "/viewer%2f..%2f..%2fsecret.txt",
      "/%2e%2e%2fsecret.txt",
      "/..%5csecret.txt",
      "/..%5Csecret.txt",
      "/..\\secret.txt",
      "/viewer\\..\\..\\secret.txt",
      "/" + absolute,                     // "//tmp/...": root / "/tmp/..." is absolute
      "/" + absolute_encoded,             // "/%2ftmp/..."
      "/%2F" + absolute.substr(1),
      "/%5c" + absolute.substr(1),
      "//etc/passwd",
      "/%2fetc%2fpasswd",
      "//proc/self/environ",
      "/%2fproc%2fself%2fenviron",
      "/%252e%252e/secret.txt",           // double encoding
      "/%c0%ae%c0%ae/secret.txt",         // overlong UTF-8 '.'
      "/..%c0%afsecret.txt",              // overlong UTF-8 '/'
      "/%e0%80%ae%e0%80%ae/secret.txt",
      "/..%c1%9csecret.txt",              // overlong UTF-8 '\'
      "/%u002e%u002e/secret.txt",         // IIS-style %u
      "/..%u2215secret.txt",
      "/..%00/secret.txt",
      "/leak.txt%00.html",
      "/%2e%2e",
      "/..",
      "/./../secret.txt",
      "/viewer/./index.html",             // a dot segment, even one that stays inside
      "/viewer//index.html",
      "/%",
      "/%2",
      "/%zz/secret.txt",
      "http://127.0.0.1/../secret.txt",   // absolute-form
      "*",
  };
  for (const std::string& target : targets) {
    const Reply reply = exchange(server_->port(), get(target));
    ASSERT_TRUE(reply.complete) << target;
    EXPECT_THAT(reply.status, AnyOf(400, 403, 404)) << target;
    EXPECT_THAT(reply.body, Not(HasSubstr(secret()))) << target;
    EXPECT_THAT(reply.body, Not(HasSubstr("root:"))) << target;
    EXPECT_THAT(reply.body, Not(HasSubstr("PATH="))) << target;
  }
}

TEST_F(ViewServer, RefusesALinkLeadingOutOfTheFolder) {
  for (const std::string target : {"/leak.txt", "/outside/secret.txt", "/outside/out/leak.txt"}) {
    const Reply reply = exchange(server_->port(), get(target));
    ASSERT_TRUE(reply.complete) << target;
    EXPECT_EQ(reply.status, 403) << target;
    EXPECT_THAT(reply.body, HasSubstr("leads outside the served folder")) << target;
    EXPECT_THAT(reply.body, Not(HasSubstr(secret()))) << target;
  }
}

TEST_F(ViewServer, ServesALinkThatStaysInside) {
  const Reply file_link = exchange(server_->port(), get("/alias.json"));
  EXPECT_EQ(file_link.status, 200);
  EXPECT_EQ(file_link.body, tileset_json());
  EXPECT_EQ(file_link.header("content-type"), "application/json");
  const Reply folder_link = exchange(server_->port(), get("/viewer_link/index.html"));
  EXPECT_EQ(folder_link.status, 200);
  EXPECT_EQ(folder_link.body, index_html());
  // Through a link that leaves and a path that comes back in: still outside on the way.
  const Reply round_trip = exchange(server_->port(), get("/outside/out/viewer/index.html"));
  EXPECT_EQ(round_trip.status, 200);
  EXPECT_EQ(round_trip.body, index_html());
}

TEST_F(ViewServer, RefusesAForeignHost) {
  const std::string port = std::to_string(server_->port());
  const std::string other_port = std::to_string(server_->port() == 65535 ? 1 : server_->port() + 1);
  for (const std::string& host : std::vector<std::string>{"evil.example:" + port, "evil.example", "127.0.0.1:" + other_port, "127.0.0.1",
                                 "localhost.evil.example:" + port, "127.0.0.2:" + port, "[::1]:" + port,
                                 "localhost:" + port + ".evil.example", "0.0.0.0:" + port}) {
    const Reply reply = exchange(server_->port(), request_text("/", host));
    ASSERT_TRUE(reply.complete) << host;
    EXPECT_EQ(reply.status, 421) << host;
    EXPECT_THAT(reply.body, Not(HasSubstr(index_html()))) << host;
  }
  const Reply no_host = exchange(server_->port(), "GET / HTTP/1.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(no_host.status, 400);
  const Reply two_hosts = exchange(server_->port(), "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + port +
                                                        "\r\nHost: evil.example\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(two_hosts.status, 400);
  for (const std::string& host : std::vector<std::string>{"localhost:" + port, "LocalHost:" + port, "127.0.0.1:" + port}) {
    const Reply reply = exchange(server_->port(), request_text("/", host));
    EXPECT_EQ(reply.status, 200) << host;
    EXPECT_EQ(reply.body, index_html()) << host;
  }
}

TEST_F(ViewServer, RefusesMalformedRequests) {
  const std::string host = "Host: " + server_->host() + "\r\n";
  for (const std::string& request : std::vector<std::string>{
           "GET / HTTP/1.1\r\n" + host + "Content-Length: 5\r\nConnection: close\r\n\r\nhello",
           "GET / HTTP/1.1\r\n" + host + "X-Big: " + std::string(20000, 'a') + "\r\n\r\n",
           std::string("NOT HTTP AT ALL\r\n\r\n"),
           "GET /a b HTTP/1.1\r\n" + host + "\r\n",
       }) {
    const Reply reply = exchange(server_->port(), request);
    ASSERT_TRUE(reply.complete) << request.substr(0, 40);
    EXPECT_EQ(reply.status, 400) << request.substr(0, 40);
  }
}

TEST_F(ViewServer, AnswersAHundredThousandSequentialRequests) {
  // 1,000 connections one after another, each with 100 requests sent at once (HTTP/1.1 pipelining:
  // the server answers them in order): many connections opened and closed, and many requests,
  // without waiting for a round trip per request.
  constexpr int kConnections = 1000;
  constexpr int kRequestsPerConnection = 100;
  std::string batch;
  for (int i = 0; i < kRequestsPerConnection; ++i)
    batch += request_text("/3dtiles/tileset.json", server_->host(), i + 1 < kRequestsPerConnection);
  const long address_space_before_kib = server_->status_field("VmSize");
  int answered = 0;
  for (int c = 0; c < kConnections && answered == c * kRequestsPerConnection; ++c) {
    Connection connection(server_->port());
    if (!connection.send(batch)) break;
    for (int i = 0; i < kRequestsPerConnection; ++i) {
      const Reply reply = read_reply(connection);
      if (!reply.complete || reply.status != 200 || reply.body != tileset_json()) break;
      ++answered;
    }
  }
  EXPECT_EQ(answered, kConnections * kRequestsPerConnection);
  // A bounded set of threads and no address space kept per connection (a thread per connection
  // never joined keeps its stack mapped: gigabytes after a few thousand), however many came and went.
  EXPECT_LE(server_->status_field("Threads"), 16);
  const long address_space_growth_kib = server_->status_field("VmSize") - address_space_before_kib;
  EXPECT_LT(address_space_growth_kib, 1L << 20) << "the address space grew by " << address_space_growth_kib << " kB";
}

TEST_F(ViewServer, KeepsAnsweringBesideTwoHundredSlowClients) {
  SlowClients slow = open_slow_clients(100, 80, 20);
  Connection kept(server_->port());
  for (int round = 0; round < 100; ++round) {
    slow.trickle();
    const Reply fresh = exchange(server_->port(), get("/viewer/index.html"));
    ASSERT_TRUE(fresh.complete) << "round " << round;
    EXPECT_EQ(fresh.body, index_html());
    ASSERT_TRUE(kept.send(request_text("/3dtiles/tileset.json", server_->host(), true)));
    const Reply reused = read_reply(kept);
    ASSERT_TRUE(reused.complete) << "round " << round;
    EXPECT_EQ(reused.body, tileset_json());
  }
  EXPECT_LE(server_->status_field("Threads"), 16);
}

TEST_F(ViewServer, StopsPromptlyUnderLoad) {
  SlowClients slow = open_slow_clients(100, 94, 6);
  for (int i = 0; i < 20; ++i) slow.trickle();
  // The server has taken all of them in: a request behind them is answered.
  ASSERT_EQ(exchange(server_->port(), get("/")).status, 200);
  const std::optional<int> exit_code = server_->stop(SIGINT, kStopBound);
  ASSERT_TRUE(exit_code.has_value()) << "utexgen view still runs after Ctrl-C";
  EXPECT_EQ(*exit_code, 0);
  for (auto& c : slow.silent) EXPECT_TRUE(c.closed_by_peer(kReplyBound));
}

TEST_F(ViewServer, StreamsALargeFileToParallelClientsWithBoundedMemory) {
  ASSERT_EQ(exchange(server_->port(), get("/")).status, 200);
  const long rss_before_kib = server_->status_field("VmRSS");
  ASSERT_GT(rss_before_kib, 0);
  constexpr int kDownloads = 6;
  std::vector<LargeFileCheck> checks(kDownloads);
  std::vector<Reply> replies(kDownloads);
  std::vector<std::thread> downloads;
  for (int i = 0; i < kDownloads; ++i)
    downloads.emplace_back([&, i] {
      Connection connection(server_->port());
      if (connection.send(get("/tiles/large.bin"))) replies[i] = read_reply(connection, false, checks[i].sink());
    });
  for (auto& t : downloads) t.join();
  for (int i = 0; i < kDownloads; ++i) {
    ASSERT_TRUE(replies[i].complete) << "download " << i;
    EXPECT_EQ(replies[i].header("content-type"), "application/octet-stream");
    EXPECT_EQ(replies[i].body_size, kLargeFileSize) << "download " << i;
    EXPECT_EQ(checks[i].offset, kLargeFileSize) << "download " << i;
    EXPECT_EQ(checks[i].wrong, 0u) << "download " << i;
  }
  // Holding even one copy of the file would raise the peak by its size.
  const long peak_kib = server_->status_field("VmHWM");
  EXPECT_LT(peak_kib - rss_before_kib, static_cast<long>(kLargeFileSize / 1024 / 2))
      << "peak " << peak_kib << " kB, before the downloads " << rss_before_kib << " kB";
}

TEST_F(ViewServer, OutWithoutAViewerOrABusyPortIsAnError) {
  const fs::path empty = root() / "empty";
  fs::create_directories(empty);
  Spawn no_viewer;
  no_viewer.args = {"view", empty.string(), "--port", "0"};
  no_viewer.log = root() / "no_viewer.log";
  const Outcome without = run_utexgen(no_viewer);
  EXPECT_EQ(without.exit_code, 2);
  EXPECT_THAT(without.log, HasSubstr("viewer/index.html does not exist"));

  Spawn busy;
  busy.args = {"view", out().string(), "--port", std::to_string(server_->port())};
  busy.log = root() / "busy.log";
  const Outcome taken = run_utexgen(busy);
  EXPECT_EQ(taken.exit_code, 1);
  EXPECT_THAT(taken.log, HasSubstr("cannot listen on 127.0.0.1:" + std::to_string(server_->port())));
}

}  // namespace
}  // namespace utx::test
