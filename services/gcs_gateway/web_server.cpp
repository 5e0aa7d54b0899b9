#include "web_server.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "dsaa/core/clock.hpp"
#include "dsaa/core/log_limiter.hpp"

namespace dsaa::gcs {

namespace {
using Server = websocketpp::server<websocketpp::config::asio>;
namespace status = websocketpp::http::status_code;
constexpr size_t kMaxBufferedBytes = 4u << 20;  // a client this far behind misses snapshots
constexpr size_t kMaxLoggedTarget = 160;        // bytes of a refused target quoted in the log

const std::map<std::string, std::string> kMime = {
    {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
    {".css", "text/css; charset=utf-8"},   {".json", "application/json"},
    {".png", "image/png"},                 {".svg", "image/svg+xml"},
};

// A request target as it may appear in a log line: printable ASCII kept, other bytes \xNN.
std::string printable(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size() && i < kMaxLoggedTarget; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (s.size() > kMaxLoggedTarget) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}
}  // namespace

struct WebServer::Impl {
  Server server;
  std::filesystem::path root;  // canonical
  OriginPolicy policy;
  std::shared_ptr<spdlog::logger> log;
  std::thread thread;
  mutable std::mutex m;
  std::set<websocketpp::connection_hdl, std::owner_less<websocketpp::connection_hdl>> conns;
  std::string latest = "{}";
  std::atomic<uint64_t> http{0}, sent{0};
  std::array<std::atomic<uint64_t>, static_cast<size_t>(Refusal::kCount)> refused{};
  uint16_t port = 0;
  // Handler exceptions are not expected, but if some request makes one each time, its log is
  // rate-limited with counts (5 at once, 1/s), like the uplink's refusals.
  core::MonotonicClock mono;
  core::LogLimiter error_log{1.0, 5.0};

  template <class... Args>
  void log_error(fmt::format_string<Args...> f, Args&&... args) {
    if (!log) return;
    const auto held = error_log.admit(mono.now_ns(), "handler_exception");
    if (!held) return;
    log->error("{}{}{}", fmt::format(f, std::forward<Args>(args)...), held->empty() ? "" : "; ", *held);
  }

  /// Counts a refusal and logs the first one of each reason (a scan must not flood the log).
  /// `header`: the request header that was refused (Host, Origin), quoted in the log.
  void refuse(Server::connection_type& con, Refusal r, websocketpp::http::status_code::value code,
              const char* header = nullptr) {
    if (refused[static_cast<size_t>(r)].fetch_add(1) == 0 && log) {
      const std::string why =
          header ? fmt::format("{} ({} '{}')", refusal_name(r), header, printable(con.get_request_header(header)))
                 : refusal_name(r);
      log->warn("web monitor refused {} '{}' from {}: {} (answered {}); further '{}' refusals are only counted "
                "(web.refused.{})",
                con.get_request().get_method(), printable(con.get_resource()), con.get_remote_endpoint(), why,
                static_cast<int>(code), refusal_name(r), refusal_name(r));
    }
    con.set_status(code);
    con.append_header("Content-Type", "text/plain; charset=utf-8");
    con.set_body(code == status::not_found ? "not found\n" : code == status::forbidden ? "forbidden\n" : "refused\n");
  }

  /// The Host header names this server (OriginPolicy::host_allowed).
  bool host_ok(Server::connection_type& con) {
    asio::error_code ec;
    asio::ip::address local = con.get_socket().local_endpoint(ec).address();
    if (ec) return false;
    if (local.is_v6() && local.to_v6().is_v4_mapped()) local = asio::ip::make_address_v4(asio::ip::v4_mapped, local.to_v6());
    return policy.host_allowed(con.get_request_header("Host"), local.to_string(), local.is_loopback());
  }

  void on_http(websocketpp::connection_hdl h) {
    auto con = server.get_con_from_hdl(h);
    ++http;
    con->append_header("X-Content-Type-Options", "nosniff");
    try {
      serve(*con);
    } catch (const std::exception& e) {  // never let one request stop the server thread
      log_error("web monitor: '{}': {}", printable(con->get_resource()), e.what());
      con->set_status(status::internal_server_error);
      con->set_body("");
    }
  }

  void serve(Server::connection_type& con) {
    if (!host_ok(con)) return refuse(con, Refusal::kHost, status::forbidden, "Host");
    if (con.get_request().get_method() != "GET") {
      con.append_header("Allow", "GET");
      return refuse(con, Refusal::kMethod, status::method_not_allowed);
    }
    const TargetCheck target = check_target(con.get_resource());
    if (target.refusal != Refusal::kNone) return refuse(con, target.refusal, status::not_found);
    if (target.path == "status.json") {
      std::lock_guard<std::mutex> l(m);
      con.set_body(latest);
      con.append_header("Content-Type", "application/json");
      con.append_header("Cache-Control", "no-store");
      con.set_status(status::ok);
      return;
    }
    const ResolvedFile file = resolve_under(root, target.path);
    if (file.refusal != Refusal::kNone) return refuse(con, file.refusal, status::not_found);
    std::ifstream in(file.file, std::ios::binary);
    if (!in) return refuse(con, Refusal::kNotFound, status::not_found);
    std::ostringstream ss;
    ss << in.rdbuf();
    const auto it = kMime.find(file.file.extension().string());
    con.append_header("Content-Type", it == kMime.end() ? "application/octet-stream" : it->second);
    con.set_body(ss.str());
    con.set_status(status::ok);
  }

  /// A WebSocket upgrade: only to /ws, from this server's Host and an allowed Origin.
  bool validate(websocketpp::connection_hdl h) {
    auto con = server.get_con_from_hdl(h);
    try {
      Refusal r = Refusal::kNone;
      if (!host_ok(*con)) {
        r = Refusal::kHost;
      } else if (!policy.origin_allowed(con->get_request_header("Origin"), con->get_request_header("Host"))) {
        r = Refusal::kOrigin;
      } else if (con->get_resource() != "/ws") {
        r = Refusal::kWsPath;
      }
      if (r == Refusal::kNone) return true;
      if (r == Refusal::kWsPath) {
        refuse(*con, r, status::not_found);
      } else {
        refuse(*con, r, status::forbidden, r == Refusal::kHost ? "Host" : "Origin");
      }
      return false;
    } catch (const std::exception& e) {
      log_error("web monitor: WebSocket '{}': {}", printable(con->get_resource()), e.what());
      return false;
    }
  }
};

WebServer::WebServer(const WebServerOptions& options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  std::error_code fec;
  I.root = std::filesystem::canonical(options.root, fec);
  if (fec || !std::filesystem::is_directory(I.root)) {
    throw std::runtime_error("web monitor: root '" + options.root + "' is not a folder");
  }
  try {
    I.policy = OriginPolicy(options.allowed_origins);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("web monitor: allowed origin ") + e.what());
  }
  I.log = std::move(log);
  I.server.clear_access_channels(websocketpp::log::alevel::all);
  I.server.clear_error_channels(websocketpp::log::elevel::all);
  I.server.init_asio();
  I.server.set_reuse_addr(true);
  // The page sends nothing: no request bodies, no WebSocket messages of any size.
  I.server.set_max_http_body_size(0);
  I.server.set_max_message_size(1024);
  I.server.set_http_handler([this](websocketpp::connection_hdl h) { impl_->on_http(h); });
  I.server.set_validate_handler([this](websocketpp::connection_hdl h) { return impl_->validate(h); });
  I.server.set_open_handler([this](websocketpp::connection_hdl h) {
    std::string first;
    {
      std::lock_guard<std::mutex> l(impl_->m);
      impl_->conns.insert(h);
      first = impl_->latest;
    }
    websocketpp::lib::error_code ec;
    impl_->server.send(h, first, websocketpp::frame::opcode::text, ec);
  });
  I.server.set_close_handler([this](websocketpp::connection_hdl h) {
    std::lock_guard<std::mutex> l(impl_->m);
    impl_->conns.erase(h);
  });
  I.server.set_fail_handler([this](websocketpp::connection_hdl h) {
    std::lock_guard<std::mutex> l(impl_->m);
    impl_->conns.erase(h);
  });
  websocketpp::lib::error_code ec;
  const std::string& address = options.address;
  asio::ip::tcp::endpoint ep(asio::ip::make_address(address, ec), options.port);
  if (ec) throw std::runtime_error("web monitor: '" + address + "' is not an IP address");
  I.server.listen(ep, ec);
  if (ec) {
    throw std::runtime_error("web monitor: cannot listen on " + address + ":" + std::to_string(options.port) + ": " +
                             ec.message());
  }
  I.server.start_accept(ec);
  if (ec) throw std::runtime_error("web monitor: accept on " + address + ": " + ec.message());
  asio::error_code aec;
  I.port = I.server.get_local_endpoint(aec).port();
  I.thread = std::thread([this] {
    try {
      impl_->server.run();
    } catch (const std::exception& e) {
      if (impl_->log) impl_->log->error("web monitor stopped: {}", e.what());
    }
  });
}

WebServer::~WebServer() {
  Impl& I = *impl_;
  websocketpp::lib::error_code ec;
  I.server.stop_listening(ec);
  {
    std::lock_guard<std::mutex> l(I.m);
    for (const auto& h : I.conns) I.server.close(h, websocketpp::close::status::going_away, "gateway stopping", ec);
  }
  I.server.stop();
  if (I.thread.joinable()) I.thread.join();
}

uint16_t WebServer::port() const { return impl_->port; }

void WebServer::publish(std::string json) {
  auto shared = std::make_shared<std::string>(std::move(json));
  {
    std::lock_guard<std::mutex> l(impl_->m);
    impl_->latest = *shared;
  }
  // Send on the server's own thread: websocketpp connections are not written from two threads.
  asio::post(impl_->server.get_io_service(), [this, shared] {
    std::vector<websocketpp::connection_hdl> hs;
    {
      std::lock_guard<std::mutex> l(impl_->m);
      hs.assign(impl_->conns.begin(), impl_->conns.end());
    }
    for (const auto& h : hs) {
      websocketpp::lib::error_code ec;
      auto con = impl_->server.get_con_from_hdl(h, ec);
      if (ec || con->get_buffered_amount() > kMaxBufferedBytes) continue;  // slow client: skip a frame
      impl_->server.send(h, *shared, websocketpp::frame::opcode::text, ec);
      if (!ec) ++impl_->sent;
    }
  });
}

size_t WebServer::clients() const {
  std::lock_guard<std::mutex> l(impl_->m);
  return impl_->conns.size();
}
uint64_t WebServer::http_requests() const { return impl_->http.load(); }
uint64_t WebServer::ws_messages_sent() const { return impl_->sent.load(); }
std::array<uint64_t, static_cast<size_t>(Refusal::kCount)> WebServer::refusals() const {
  std::array<uint64_t, static_cast<size_t>(Refusal::kCount)> out{};
  for (size_t i = 0; i < out.size(); ++i) out[i] = impl_->refused[i].load();
  return out;
}

}  // namespace dsaa::gcs
