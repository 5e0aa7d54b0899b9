#include "udp_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace dsaa::gcs {

in_addr parse_ipv4(const std::string& address) {
  in_addr a{};
  if (inet_pton(AF_INET, address.c_str(), &a) != 1) throw std::invalid_argument("'" + address + "' is not an IPv4 address");
  return a;
}

UdpLink::UdpLink(const std::string& bind_address, uint16_t bind_port, int receive_buffer_bytes) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("udp socket: ") + std::strerror(errno));
  if (receive_buffer_bytes > 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &receive_buffer_bytes, sizeof receive_buffer_bytes) != 0)
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);
  socklen_t bl = sizeof rcvbuf_;
  ::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_, &bl);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr = parse_ipv4(bind_address);
  sa.sin_port = htons(bind_port);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("udp bind " + bind_address + ":" + std::to_string(bind_port) + ": " + why);
  }
  socklen_t len = sizeof sa;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&sa), &len);
  local_port_ = ntohs(sa.sin_port);
}

UdpLink::~UdpLink() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpLink::send_to(const std::vector<uint8_t>& data, const std::string& address, uint16_t port, std::string* error) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr = parse_ipv4(address);
  sa.sin_port = htons(port);
  const ssize_t n = ::sendto(fd_, data.data(), data.size(), 0, reinterpret_cast<sockaddr*>(&sa), sizeof sa);
  if (n == static_cast<ssize_t>(data.size())) return true;
  if (error) *error = n < 0 ? std::strerror(errno) : "short write";
  return false;
}

std::optional<Datagram> UdpLink::receive() {
  static thread_local uint8_t buf[65536];
  sockaddr_in sa{};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(uint32_t))];
  iovec iov{buf, sizeof buf};
  msghdr mh{};
  mh.msg_name = &sa;
  mh.msg_namelen = sizeof sa;
  mh.msg_iov = &iov;
  mh.msg_iovlen = 1;
  mh.msg_control = control;
  mh.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &mh, 0);
  if (n < 0) return std::nullopt;  // EAGAIN (nothing queued) or a transient error (ICMP refusal)
  for (cmsghdr* c = CMSG_FIRSTHDR(&mh); c; c = CMSG_NXTHDR(&mh, c))
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
      uint32_t d = 0;
      std::memcpy(&d, CMSG_DATA(c), sizeof d);
      drops_ = d;  // the kernel's running count for this socket
    }
  Datagram d;
  d.data.assign(buf, buf + n);
  char ip[INET_ADDRSTRLEN] = {0};
  inet_ntop(AF_INET, &sa.sin_addr, ip, sizeof ip);
  d.address = ip;
  d.port = ntohs(sa.sin_port);
  return d;
}

}  // namespace dsaa::gcs
