// Minimal POSIX TCP plumbing for the radar link (no DDS): a non-blocking server that
// broadcasts frames to every connected client, a client with bounded waits, and the
// reconnect backoff law. Every call reports failure with a reason instead of throwing,
// except construction of a server on an address that cannot be bound.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace dsaa::radar {

/// Exponential reconnect backoff: initial, initial*factor, ... capped at max.
class Backoff {
 public:
  Backoff(double initial_s, double max_s, double factor);
  /// The delay to wait before the next attempt; grows after each call.
  double next_delay_s();
  /// Back to the initial delay (after a successful connection).
  void reset() { current_s_ = initial_s_; }

 private:
  double initial_s_, max_s_, factor_, current_s_;
};

/// Listening socket plus its accepted clients. Not thread-safe; drive it from one thread.
class TcpServer {
 public:
  /// Binds and listens on address:port (port 0 picks a free port, see port()).
  /// Throws std::runtime_error naming the address and the system error.
  TcpServer(const std::string& address, uint16_t port, std::size_t max_queued_bytes = 1 << 20);
  ~TcpServer();
  TcpServer(const TcpServer&) = delete;
  TcpServer& operator=(const TcpServer&) = delete;

  uint16_t port() const { return port_; }
  /// Accepts pending connections, flushes queued bytes, drops closed clients. Waits up to
  /// timeout_ms for activity. Returns the number of newly accepted clients.
  int poll(int timeout_ms);
  /// Queues bytes for every client (a client whose queue exceeds max_queued_bytes is
  /// dropped as too slow) and sends what the sockets take now.
  void broadcast(const std::vector<uint8_t>& bytes);
  /// Closes every client connection (the listening socket stays).
  void disconnect_all();
  std::size_t client_count() const { return clients_.size(); }
  /// Clients dropped so far (closed by peer, send error, too slow).
  uint64_t clients_dropped() const { return dropped_; }

 private:
  struct Client {
    int fd;
    std::deque<uint8_t> out;
  };
  bool flush(Client& c);  // false when the client must be dropped
  void keep_or_drop(Client& c, bool alive, std::vector<Client>& keep);
  int listen_fd_ = -1;
  uint16_t port_ = 0;
  std::size_t max_queued_;
  std::vector<Client> clients_;
  uint64_t dropped_ = 0;
};

/// A blocking-with-timeout TCP client connection.
class TcpClient {
 public:
  TcpClient() = default;
  ~TcpClient();
  TcpClient(const TcpClient&) = delete;
  TcpClient& operator=(const TcpClient&) = delete;

  /// Connects within timeout_ms; false with `error` set on failure.
  bool connect(const std::string& host, uint16_t port, int timeout_ms, std::string& error);
  bool connected() const { return fd_ >= 0; }
  void close();
  /// Reads up to n bytes, waiting at most timeout_ms: > 0 bytes read, 0 timeout,
  /// -1 connection closed or failed (`error` says why; the client is then closed).
  long read(uint8_t* buf, std::size_t n, int timeout_ms, std::string& error);
  /// Sends all bytes (blocking, bounded by timeout_ms); false on failure.
  bool write_all(const uint8_t* buf, std::size_t n, int timeout_ms, std::string& error);

 private:
  int fd_ = -1;
};

}  // namespace dsaa::radar
