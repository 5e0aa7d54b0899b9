// The web monitor's real server (WebServer) on loopback, spoken to with raw sockets: the page,
// every traversal form of the issue, symlinks out of the root, Host and Origin checks on HTTP
// and WebSocket upgrades, refusals counted and logged once per reason, and a bounded fuzz loop
// of random and mutated requests after which the server still serves the page.
#include "web_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;
using dsaa::gcs::Refusal;
using dsaa::gcs::WebServer;
using dsaa::gcs::WebServerOptions;

namespace {

constexpr const char* kSecret = "SECRET-OUTSIDE-THE-WEB-ROOT";

struct Reply {
  std::string raw;
  int status = 0;  // 0: no status line (closed, reset or timed out first)
  std::string body;
  bool timed_out = false;
  std::string header(const std::string& name) const {
    const std::string head = raw.substr(0, raw.find("\r\n\r\n"));
    const size_t at = head.find("\r\n" + name + ": ");
    if (at == std::string::npos) return {};
    const size_t from = at + name.size() + 4;
    return head.substr(from, head.find("\r\n", from) - from);
  }
};

/// Sends `request` on a fresh loopback connection and reads the answer: to the end of the
/// headers (`until_headers`, for a WebSocket upgrade) or until the server closes. Bounded by
/// `timeout_ms`. With `half_close`, our side is shut after the request, so an incomplete
/// request ends with EOF instead of the server's handshake timeout.
Reply talk(uint16_t port, const std::string& request, bool until_headers = false, int timeout_ms = 3000) {
  Reply r;
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return r;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return r;
  }
  for (size_t off = 0; off < request.size();) {
    const ssize_t n = ::send(fd, request.data() + off, request.size() - off, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server may close before reading all of an oversize request
    off += static_cast<size_t>(n);
  }
  if (!until_headers) ::shutdown(fd, SHUT_WR);
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  char buf[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    pollfd p{fd, POLLIN, 0};
    if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) {
      r.timed_out = true;
      break;
    }
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;  // EOF or reset
    r.raw.append(buf, static_cast<size_t>(n));
    if (until_headers && r.raw.find("\r\n\r\n") != std::string::npos) break;
  }
  ::close(fd);
  if (r.raw.rfind("HTTP/1.1 ", 0) == 0 && r.raw.size() >= 12) r.status = std::atoi(r.raw.c_str() + 9);
  if (const size_t h = r.raw.find("\r\n\r\n"); h != std::string::npos) r.body = r.raw.substr(h + 4);
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class GcsWebServer : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("dsaa_web_server_" + std::to_string(::getpid()));
    fs::remove_all(base_);
    root_ = base_ / "root";
    fs::create_directories(root_ / "vendor");
    std::ofstream(root_ / "index.html") << "<html>DSAA monitor test page</html>\n";
    std::ofstream(root_ / "monitor.js") << "// monitor\n";
    std::ofstream(root_ / "vendor" / "d3.min.js") << "// d3 stand-in\n";
    std::ofstream(root_ / ".hidden") << kSecret;
    std::ofstream(base_ / "secret.txt") << kSecret << "\n";
    fs::create_symlink(base_ / "secret.txt", root_ / "secret.txt");
    fs::create_directory_symlink(base_, root_ / "up");
    log_ = std::make_shared<spdlog::logger>("web_test", std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text_));
    server_ = start({});
    port_ = server_->port();
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(base_);
  }
  std::unique_ptr<WebServer> start(std::vector<std::string> origins) {
    WebServerOptions o;
    o.address = "127.0.0.1";
    o.port = 0;
    o.root = root_.string();
    o.allowed_origins = std::move(origins);
    return std::make_unique<WebServer>(o, log_);
  }
  std::string host() const { return "127.0.0.1:" + std::to_string(port_); }
  Reply get(const std::string& target, const std::string& extra_headers = "") {
    return talk(port_, "GET " + target + " HTTP/1.1\r\nHost: " + host() + "\r\n" + extra_headers + "\r\n");
  }
  std::string upgrade(const std::string& target, const std::string& headers) const {
    return "GET " + target + " HTTP/1.1\r\n" + headers +
           "Upgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
           "Sec-WebSocket-Version: 13\r\n\r\n";
  }
  Reply ws(const std::string& origin, const std::string& host_header = "", uint16_t port = 0) {
    const std::string h = host_header.empty() ? host() : host_header;
    const std::string o = origin.empty() ? "" : "Origin: " + origin + "\r\n";
    return talk(port ? port : port_, upgrade("/ws", "Host: " + h + "\r\n" + o), true);
  }
  uint64_t refused(Refusal r) const { return server_->refusals()[static_cast<size_t>(r)]; }
  size_t log_lines_with(const std::string& what) const {
    std::istringstream in(log_text_.str());
    size_t n = 0;
    for (std::string line; std::getline(in, line);) n += line.find(what) != std::string::npos;
    return n;
  }

  fs::path base_, root_;
  std::ostringstream log_text_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<WebServer> server_;
  uint16_t port_ = 0;
};

}  // namespace

TEST_F(GcsWebServer, ServesThePageItsVendorFilesAndTheSnapshot) {
  const Reply page = get("/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.body, slurp(root_ / "index.html"));
  EXPECT_EQ(page.header("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(page.header("X-Content-Type-Options"), "nosniff");
  const Reply d3 = get("/vendor/d3.min.js");
  EXPECT_EQ(d3.status, 200);
  EXPECT_EQ(d3.body, slurp(root_ / "vendor" / "d3.min.js"));
  EXPECT_EQ(d3.header("Content-Type"), "text/javascript; charset=utf-8");
  server_->publish(R"({"time_ns":1})");
  const Reply snap = get("/status.json?t=5");
  EXPECT_EQ(snap.status, 200);
  EXPECT_EQ(snap.body, R"({"time_ns":1})");
  EXPECT_EQ(talk(port_, "GET / HTTP/1.1\r\nHost: localhost:" + std::to_string(port_) + "\r\n\r\n").status, 200);
}

TEST_F(GcsWebServer, EveryTraversalFormIsNotFoundAndLeaksNothing) {
  const std::string secret_abs = fs::canonical(base_ / "secret.txt").string();  // starts with '/'
  const std::vector<std::pair<std::string, Refusal>> cases = {
      {"//etc/passwd", Refusal::kEmptySegment},  // the issue's report
      {"/" + secret_abs, Refusal::kEmptySegment},
      {"//" + secret_abs.substr(1), Refusal::kEmptySegment},
      {"/../secret.txt", Refusal::kDotSegment},
      {"/vendor/../../secret.txt", Refusal::kDotSegment},
      {"/../../../../../../etc/passwd", Refusal::kDotSegment},
      {"/%2e%2e/secret.txt", Refusal::kDotSegment},
      {"/%2E%2E/%2E%2E/etc/passwd", Refusal::kDotSegment},
      {"/%2e%2e%2fsecret.txt", Refusal::kEncodedSeparator},
      {"/..%2fsecret.txt", Refusal::kEncodedSeparator},
      {"/%2fetc%2fpasswd", Refusal::kEncodedSeparator},
      {"/..%5csecret.txt", Refusal::kEncodedSeparator},
      {"/..\\secret.txt", Refusal::kBackslash},
      {"/\\etc\\passwd", Refusal::kBackslash},
      {"/index.html%00.js", Refusal::kNul},
      {std::string("/index.html\0.js", 15), Refusal::kNul},
      {"/%252e%252e/secret.txt", Refusal::kBadName},
      {"/" + std::string(2000, 'a'), Refusal::kTooLong},
      {"/" + std::string(600, 'a') + "/../" + std::string(600, 'b'), Refusal::kTooLong},
      {"http://127.0.0.1/etc/passwd", Refusal::kNotOriginForm},
      {"/secret.txt", Refusal::kOutsideRoot},   // a symlink in the root pointing out of it
      {"/up/secret.txt", Refusal::kOutsideRoot},  // a folder symlink out of the root
      {"/.hidden", Refusal::kHidden},
      {"/vendor", Refusal::kNotRegular},
      {"/vendor/", Refusal::kEmptySegment},
      {"/missing.html", Refusal::kNotFound},
  };
  for (const auto& [target, reason] : cases) {
    for (int repeat = 0; repeat < 2; ++repeat) {
      const uint64_t before = refused(reason);
      const Reply r = get(target);
      EXPECT_EQ(r.status, 404) << "'" << target.substr(0, 80) << "': " << r.raw.substr(0, 200);
      EXPECT_EQ(r.raw.find(kSecret), std::string::npos) << target;
      EXPECT_EQ(r.raw.find("root:"), std::string::npos) << target;
      EXPECT_EQ(r.body, "not found\n") << target;
      EXPECT_EQ(refused(reason), before + 1) << target << " not counted as " << dsaa::gcs::refusal_name(reason);
    }
  }
  // A request line beyond websocketpp's 16000-byte header limit never reaches the handler:
  // refused by the parser (431) or the connection is dropped; never served.
  const Reply huge = get("/" + std::string(20000, 'a'));
  EXPECT_TRUE(huge.status == 0 || huge.status >= 400) << huge.raw.substr(0, 100);
  EXPECT_EQ(huge.raw.find(kSecret), std::string::npos);
  // Logged once per reason, not once per request.
  EXPECT_EQ(log_lines_with("web.refused.empty_segment)"), 1u) << log_text_.str();
  EXPECT_EQ(log_lines_with("web.refused.dot_segment)"), 1u);
  EXPECT_EQ(log_lines_with("web.refused.outside_root)"), 1u);
  EXPECT_EQ(get("/").status, 200);  // and the page is still served
}

TEST_F(GcsWebServer, OnlyGetAndOnlyToThisServersHost) {
  const Reply post = talk(port_, "POST /index.html HTTP/1.1\r\nHost: " + host() + "\r\n\r\n");
  EXPECT_EQ(post.status, 405);
  EXPECT_EQ(post.header("Allow"), "GET");
  EXPECT_EQ(refused(Refusal::kMethod), 1u);
  const Reply body = talk(port_, "POST / HTTP/1.1\r\nHost: " + host() + "\r\nContent-Length: 5\r\n\r\nabcde");
  EXPECT_EQ(body.status, 413);  // no request bodies at all
  // DNS rebinding: a foreign name resolved to 127.0.0.1 still carries its own Host header.
  const Reply rebound = talk(port_, "GET /status.json HTTP/1.1\r\nHost: evil.example:" + std::to_string(port_) + "\r\n\r\n");
  EXPECT_EQ(rebound.status, 403);
  EXPECT_EQ(refused(Refusal::kHost), 1u);
  EXPECT_EQ(talk(port_, "GET / HTTP/1.1\r\nHost: bad host\r\n\r\n").status, 403);
}

TEST_F(GcsWebServer, WebSocketOnlyFromTheSameOriginOrNoBrowser) {
  server_->publish(R"({"time_ns":2})");
  const Reply same = ws("http://" + host());
  EXPECT_EQ(same.status, 101) << same.raw;
  const Reply none = ws("");  // a program, not a browser page (the node clients, websocat)
  EXPECT_EQ(none.status, 101) << none.raw;
  for (const std::string& origin : {std::string("http://evil.example"), "http://127.0.0.1:" + std::to_string(port_ + 1),
                                   std::string("null"), "https://" + host(), std::string("http://127.0.0.1")}) {
    const Reply r = ws(origin);
    EXPECT_EQ(r.status, 403) << origin << ": " << r.raw;
  }
  EXPECT_EQ(refused(Refusal::kOrigin), 5u);
  EXPECT_EQ(log_lines_with("web.refused.origin)"), 1u);
  EXPECT_EQ(log_lines_with("(Origin 'http://evil.example')"), 1u) << log_text_.str();
  // Rebinding: Origin equals Host, but Host is not this server's.
  const std::string evil = "evil.example:" + std::to_string(port_);
  EXPECT_EQ(ws("http://" + evil, evil).status, 403);
  EXPECT_EQ(refused(Refusal::kHost), 1u);
  const Reply elsewhere = talk(port_, upgrade("/status.json", "Host: " + host() + "\r\n"), true);
  EXPECT_EQ(elsewhere.status, 404);
  EXPECT_EQ(refused(Refusal::kWsPath), 1u);
}

TEST_F(GcsWebServer, AClientMessageOverOneKibCloses) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port_);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  const std::string hs = upgrade("/ws", "Host: " + host() + "\r\n");
  ASSERT_EQ(::send(fd, hs.data(), hs.size(), MSG_NOSIGNAL), static_cast<ssize_t>(hs.size()));
  // A masked text frame of 2000 bytes (RFC 6455 5.2: 126 = 16-bit length follows).
  std::string frame = {'\x81', static_cast<char>(0x80 | 126), static_cast<char>(2000 >> 8), static_cast<char>(2000 & 0xff),
                       1, 2, 3, 4};
  for (int i = 0; i < 2000; ++i) frame += static_cast<char>('x' ^ (i % 4 + 1));
  ASSERT_EQ(::send(fd, frame.data(), frame.size(), MSG_NOSIGNAL), static_cast<ssize_t>(frame.size()));
  // Read the 101, the first snapshot and then the server's close frame.
  std::string in;
  char buf[4096];
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    in.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  ASSERT_EQ(in.rfind("HTTP/1.1 101", 0), 0u) << in;
  // Unmasked server close frame: 0x88, payload length, then the status code 1009 (0x03F1).
  const size_t close = in.find('\x88', in.find("\r\n\r\n"));
  ASSERT_NE(close, std::string::npos) << "no close frame after an oversize message";
  EXPECT_EQ(in.substr(close + 2, 2), std::string("\x03\xf1", 2)) << "close status is not 1009 (message too big)";
  EXPECT_EQ(get("/").status, 200);
}

TEST_F(GcsWebServer, AllowedOriginsAreAcceptedAndOthersStillRefused) {
  auto listed = start({"http://evil.example", "https://ops.example:8443"});
  EXPECT_EQ(ws("http://evil.example", "", listed->port()).status, 101);
  EXPECT_EQ(ws("https://ops.example:8443", "", listed->port()).status, 101);
  EXPECT_EQ(ws("http://ops.example:8443", "", listed->port()).status, 403);
  EXPECT_THROW(start({"evil.example"}), std::runtime_error);
}

TEST_F(GcsWebServer, BadRootFailsAtStartup) {
  WebServerOptions o;
  o.root = (base_ / "no_such_folder").string();
  EXPECT_THROW(WebServer(o, log_), std::runtime_error);
  o.root = (root_ / "index.html").string();
  EXPECT_THROW(WebServer(o, log_), std::runtime_error);
}

// Random and mutated requests (fixed seed, bounded count). Properties: every answer arrives
// (no hang), a 200 carries only a file of the root or the snapshot, nothing outside the root
// ever appears, and the page is still served between and after the batches.
TEST_F(GcsWebServer, FuzzedRequestsNeverLeakAndNeverStopTheServer) {
  constexpr int kRequests = 1500;
  std::mt19937 rng(12);
  server_->publish(R"({"time_ns":3})");
  const std::set<std::string> served = {slurp(root_ / "index.html"), slurp(root_ / "monitor.js"),
                                        slurp(root_ / "vendor" / "d3.min.js"), R"({"time_ns":3})"};
  const std::string h = "Host: " + host() + "\r\n";
  const std::vector<std::string> corpus = {
      "GET / HTTP/1.1\r\n" + h + "\r\n",
      "GET /vendor/d3.min.js HTTP/1.1\r\n" + h + "\r\n",
      "GET /status.json?x=1 HTTP/1.1\r\n" + h + "\r\n",
      upgrade("/ws", h + "Origin: http://" + host() + "\r\n"),
  };
  const std::vector<std::string> tokens = {
      "/", "//", "..", ".", "%2e", "%2E%2e", "%2f", "%5c", "\\", "%00", std::string(1, '\0'), "%", "%%", "%g0",
      "\r\n", "\n", " ", "\t", "?", "#", "http://", "secret.txt", "up/", ".hidden", "%252e", "\xff\xfe", "index.html",
      "vendor", "HTTP/1.0", "HTTP/9.9", "Host: evil.example\r\n", "Origin: http://evil.example\r\n",
      "Content-Length: 5\r\n", "Transfer-Encoding: chunked\r\n", "Upgrade: websocket\r\n", std::string(3000, 'A')};
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  auto page_ok = [&] {
    const Reply r = get("/");
    return r.status == 200 && r.body == slurp(root_ / "index.html");
  };
  std::map<int, int> by_status;
  int hung = 0;
  for (int i = 0; i < kRequests; ++i) {
    std::string req;
    switch (i % 3) {
      case 0: {  // random bytes, sometimes behind a method
        req = pick(2) ? "GET " : "";
        for (size_t n = pick(400); n > 0; --n) req += static_cast<char>(pick(256));
        req += "\r\n\r\n";
        break;
      }
      case 1: {  // a request line of random tokens
        req = "GET /";
        for (size_t n = 1 + pick(8); n > 0; --n) req += tokens[pick(tokens.size())];
        req += " HTTP/1.1\r\n" + h + "\r\n";
        break;
      }
      default: {  // a valid request with 1-6 mutations
        req = corpus[pick(corpus.size())];
        for (size_t n = 1 + pick(6); n > 0; --n) {
          const size_t at = pick(req.size() + 1);
          switch (pick(4)) {
            case 0: if (at < req.size()) req[at] = static_cast<char>(pick(256)); break;
            case 1: req.insert(at, tokens[pick(tokens.size())]); break;
            case 2: req.erase(at, pick(8)); break;
            default: req.insert(at, req.substr(at, pick(16))); break;
          }
        }
      }
    }
    const Reply r = talk(port_, req, false, 3000);
    hung += r.timed_out;
    ++by_status[r.status];
    ASSERT_EQ(r.raw.find(kSecret), std::string::npos) << "request " << i << " leaked: " << req.substr(0, 200);
    if (r.status == 200) {
      EXPECT_EQ(served.count(r.body), 1u) << "request " << i << " served something else: " << req.substr(0, 200);
    }
    if (i % 100 == 99) {
      ASSERT_TRUE(page_ok()) << "page not served after request " << i << ": " << req.substr(0, 200);
    }
  }
  ASSERT_TRUE(page_ok());
  EXPECT_EQ(hung, 0);
  // No request threw inside the handlers (they log at error level when one does). Malformed
  // WebSocket handshakes answered 400/500 by websocketpp itself never reach them.
  EXPECT_EQ(log_lines_with("[error]"), 0u) << log_text_.str();
  std::ostringstream tally;
  for (const auto& [code, n] : by_status) tally << " " << code << ":" << n;
  std::printf("%d fuzzed requests, answers by status (0 = closed without one):%s\n", kRequests, tally.str().c_str());
  uint64_t total = 0;
  for (uint64_t n : server_->refusals()) total += n;
  EXPECT_GT(total, 0u);
}
