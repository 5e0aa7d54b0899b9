// The web monitor's HTTP + WebSocket server (websocketpp on standalone asio). Serves the page's
// static files from one folder, GET /status.json (the latest snapshot), and pushes each
// snapshot to every WebSocket client at /ws. What it refuses, and why: web_policy.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "web_policy.hpp"

namespace spdlog { class logger; }

namespace dsaa::gcs {

struct WebServerOptions {
  std::string address = "127.0.0.1";
  uint16_t port = 0;  // 0: any free port
  std::string root;   // folder of the page's files
  std::vector<std::string> allowed_origins;  // besides the same origin (OriginPolicy)
};

class WebServer {
 public:
  /// Listens on `address:port` and serves files from `root`. Throws std::runtime_error naming
  /// the address when it cannot listen, the root when it is not a folder, an origin that is not one.
  WebServer(const WebServerOptions& options, std::shared_ptr<spdlog::logger> log);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  uint16_t port() const;
  /// Publishes a JSON snapshot: kept for /status.json and sent to every client (thread-safe).
  void publish(std::string json);
  size_t clients() const;
  uint64_t http_requests() const;
  uint64_t ws_messages_sent() const;
  /// Refused requests so far, indexed by Refusal (kNone stays 0).
  std::array<uint64_t, static_cast<size_t>(Refusal::kCount)> refusals() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dsaa::gcs
