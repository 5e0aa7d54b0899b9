#include "dsaa/radar/tcp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace dsaa::radar {
namespace {

std::string sys_error(const std::string& what) { return what + ": " + std::strerror(errno); }

void set_nonblocking(int fd) {
  const int flags = fcntl(fd, F_GETFL, 0);
  fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

bool resolve(const std::string& host, uint16_t port, sockaddr_in& out, std::string& error) {
  std::memset(&out, 0, sizeof out);
  out.sin_family = AF_INET;
  out.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &out.sin_addr) == 1) return true;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || res == nullptr) {
    error = "cannot resolve '" + host + "': " + gai_strerror(rc);
    return false;
  }
  out.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
  freeaddrinfo(res);
  return true;
}

}  // namespace

Backoff::Backoff(double initial_s, double max_s, double factor)
    : initial_s_(initial_s), max_s_(max_s), factor_(factor), current_s_(initial_s) {
  if (!(initial_s > 0) || !(max_s >= initial_s) || !(factor >= 1.0)) {
    throw std::invalid_argument("backoff: need initial > 0, max >= initial, factor >= 1");
  }
}

double Backoff::next_delay_s() {
  const double d = current_s_;
  current_s_ = std::min(current_s_ * factor_, max_s_);
  return d;
}

// ---------------------------------------------------------------------------------------------

TcpServer::TcpServer(const std::string& address, uint16_t port, std::size_t max_queued_bytes)
    : max_queued_(max_queued_bytes) {
  sockaddr_in sa{};
  std::string err;
  if (!resolve(address, port, sa, err)) throw std::runtime_error("radar TCP server: " + err);
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error(sys_error("radar TCP server: socket"));
  const int one = 1;
  setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0 || ::listen(listen_fd_, 8) != 0) {
    const std::string e = sys_error("radar TCP server: bind/listen on " + address + ":" + std::to_string(port));
    ::close(listen_fd_);
    listen_fd_ = -1;
    throw std::runtime_error(e);
  }
  set_nonblocking(listen_fd_);
  socklen_t len = sizeof sa;
  getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&sa), &len);
  port_ = ntohs(sa.sin_port);
}

TcpServer::~TcpServer() {
  disconnect_all();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void TcpServer::disconnect_all() {
  for (Client& c : clients_) ::close(c.fd);
  clients_.clear();
}

bool TcpServer::flush(Client& c) {
  while (!c.out.empty()) {
    uint8_t chunk[16384];
    const std::size_t n = std::min(c.out.size(), sizeof chunk);
    std::copy_n(c.out.begin(), n, chunk);
    const ssize_t w = ::send(c.fd, chunk, n, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (w < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return true;
      return false;
    }
    c.out.erase(c.out.begin(), c.out.begin() + w);
  }
  return true;
}

void TcpServer::keep_or_drop(Client& c, bool alive, std::vector<Client>& keep) {
  if (alive) {
    keep.push_back(std::move(c));
  } else {
    ::close(c.fd);
    ++dropped_;
  }
}

int TcpServer::poll(int timeout_ms) {
  std::vector<pollfd> fds;
  fds.push_back({listen_fd_, POLLIN, 0});
  for (const Client& c : clients_) {
    fds.push_back({c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
  }
  const int rc = ::poll(fds.data(), fds.size(), timeout_ms);
  if (rc <= 0) return 0;
  // Client activity: the protocol is one-way, so readable means data to discard or EOF.
  std::vector<Client> keep;
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    Client& c = clients_[i];
    bool alive = true;
    const short ev = fds[i + 1].revents;
    if (ev & (POLLERR | POLLHUP | POLLNVAL)) alive = false;
    if (alive && (ev & POLLIN)) {
      uint8_t sink[1024];
      const ssize_t r = ::recv(c.fd, sink, sizeof sink, MSG_DONTWAIT);
      if (r == 0 || (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) alive = false;
    }
    if (alive && (ev & POLLOUT)) alive = flush(c);
    keep_or_drop(c, alive, keep);
  }
  clients_.swap(keep);
  int accepted = 0;
  if (fds[0].revents & POLLIN) {
    for (int k = 0; k < 16; ++k) {
      const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) break;
      const int one = 1;
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      clients_.push_back(Client{fd, {}});
      ++accepted;
    }
  }
  return accepted;
}

void TcpServer::broadcast(const std::vector<uint8_t>& bytes) {
  std::vector<Client> keep;
  for (Client& c : clients_) {
    bool alive = c.out.size() + bytes.size() <= max_queued_;
    if (alive) {
      c.out.insert(c.out.end(), bytes.begin(), bytes.end());
      alive = flush(c);
    }
    keep_or_drop(c, alive, keep);
  }
  clients_.swap(keep);
}

// ---------------------------------------------------------------------------------------------

TcpClient::~TcpClient() { close(); }

void TcpClient::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool TcpClient::connect(const std::string& host, uint16_t port, int timeout_ms, std::string& error) {
  close();
  sockaddr_in sa{};
  if (!resolve(host, port, sa, error)) return false;
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) {
    error = sys_error("socket");
    return false;
  }
  const std::string where = host + ":" + std::to_string(port);
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
    if (errno != EINPROGRESS) {
      error = sys_error("connect to " + where);
      close();
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    const int rc = ::poll(&p, 1, timeout_ms);
    int soerr = 0;
    socklen_t len = sizeof soerr;
    if (rc <= 0) {
      error = "connect to " + where + ": timed out";
      close();
      return false;
    }
    getsockopt(fd_, SOL_SOCKET, SO_ERROR, &soerr, &len);
    if (soerr != 0) {
      error = "connect to " + where + ": " + std::strerror(soerr);
      close();
      return false;
    }
  }
  const int one = 1;
  setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return true;
}

long TcpClient::read(uint8_t* buf, std::size_t n, int timeout_ms, std::string& error) {
  if (fd_ < 0) {
    error = "not connected";
    return -1;
  }
  pollfd p{fd_, POLLIN, 0};
  const int rc = ::poll(&p, 1, timeout_ms);
  if (rc == 0) return 0;
  if (rc < 0) {
    if (errno == EINTR) return 0;
    error = sys_error("poll");
    close();
    return -1;
  }
  const ssize_t r = ::recv(fd_, buf, n, MSG_DONTWAIT);
  if (r > 0) return static_cast<long>(r);
  if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return 0;
  error = r == 0 ? std::string("connection closed by peer") : sys_error("recv");
  close();
  return -1;
}

bool TcpClient::write_all(const uint8_t* buf, std::size_t n, int timeout_ms, std::string& error) {
  // timeout_ms bounds each wait for the socket to accept more bytes.
  std::size_t off = 0;
  while (off < n) {
    if (fd_ < 0) {
      error = "not connected";
      return false;
    }
    const ssize_t w = ::send(fd_, buf + off, n - off, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (w > 0) {
      off += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      error = sys_error("send");
      close();
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, timeout_ms) == 0) {
      error = "send timed out";
      return false;
    }
  }
  return true;
}

}  // namespace dsaa::radar
