#include "web_server.hpp"

#define ASIO_STANDALONE
#include <spdlog/spdlog.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace dsaa::gcs {

namespace {
using Server = websocketpp::server<websocketpp::config::asio>;
constexpr size_t kMaxBufferedBytes = 4u << 20;  // a client this far behind misses snapshots

const std::map<std::string, std::string> kMime = {
    {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
    {".css", "text/css; charset=utf-8"},   {".json", "application/json"},
    {".png", "image/png"},                 {".svg", "image/svg+xml"},
};
}  // namespace

struct WebServer::Impl {
  Server server;
  std::string root;
  std::shared_ptr<spdlog::logger> log;
  std::thread thread;
  mutable std::mutex m;
  std::set<websocketpp::connection_hdl, std::owner_less<websocketpp::connection_hdl>> conns;
  std::string latest = "{}";
  std::atomic<uint64_t> http{0}, sent{0};
  uint16_t port = 0;

  void on_http(websocketpp::connection_hdl h) {
    auto con = server.get_con_from_hdl(h);
    ++http;
    std::string path = con->get_resource();
    if (const auto q = path.find('?'); q != std::string::npos) path.resize(q);
    if (path == "/status.json") {
      std::lock_guard<std::mutex> l(m);
      con->set_body(latest);
      con->append_header("Content-Type", "application/json");
      con->append_header("Cache-Control", "no-store");
      con->set_status(websocketpp::http::status_code::ok);
      return;
    }
    if (path == "/") path = "/index.html";
    // Only plain file names inside root: no "..", no sub-folders beyond "vendor/".
    const bool safe = path.find("..") == std::string::npos && path.size() > 1 && path[0] == '/';
    const std::filesystem::path file = std::filesystem::path(root) / path.substr(1);
    std::ifstream in(file, std::ios::binary);
    if (!safe || !in) {
      con->set_status(websocketpp::http::status_code::not_found);
      con->set_body("not found: " + path + "\n");
      return;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    const auto it = kMime.find(file.extension().string());
    con->append_header("Content-Type", it == kMime.end() ? "application/octet-stream" : it->second);
    con->set_body(ss.str());
    con->set_status(websocketpp::http::status_code::ok);
  }
};

WebServer::WebServer(const std::string& address, uint16_t port, const std::string& root,
                     std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.root = root;
  I.log = std::move(log);
  I.server.clear_access_channels(websocketpp::log::alevel::all);
  I.server.clear_error_channels(websocketpp::log::elevel::all);
  I.server.init_asio();
  I.server.set_reuse_addr(true);
  I.server.set_http_handler([this](websocketpp::connection_hdl h) { impl_->on_http(h); });
  I.server.set_validate_handler([this](websocketpp::connection_hdl h) {
    return impl_->server.get_con_from_hdl(h)->get_resource() == "/ws";
  });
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
  asio::ip::tcp::endpoint ep(asio::ip::make_address(address, ec), port);
  if (ec) throw std::runtime_error("web monitor: '" + address + "' is not an IP address");
  I.server.listen(ep, ec);
  if (ec) throw std::runtime_error("web monitor: cannot listen on " + address + ":" + std::to_string(port) + ": " + ec.message());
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

}  // namespace dsaa::gcs
