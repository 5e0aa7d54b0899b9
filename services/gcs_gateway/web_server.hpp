// The web monitor's HTTP + WebSocket server (websocketpp on standalone asio). Serves the page's
// static files from one folder, GET /status.json (the latest snapshot), and pushes each
// snapshot to every WebSocket client at /ws.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace spdlog { class logger; }

namespace dsaa::gcs {

class WebServer {
 public:
  /// Listens on `address:port` (port 0: any free port) and serves files from `root`.
  /// Throws std::runtime_error naming the address when it cannot listen.
  WebServer(const std::string& address, uint16_t port, const std::string& root, std::shared_ptr<spdlog::logger> log);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  uint16_t port() const;
  /// Publishes a JSON snapshot: kept for /status.json and sent to every client (thread-safe).
  void publish(std::string json);
  size_t clients() const;
  uint64_t http_requests() const;
  uint64_t ws_messages_sent() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dsaa::gcs
