// The UDP socket of the ground link (POSIX): one bound socket that sends telemetry to the GCS
// and receives its datagrams without blocking.
#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dsaa::gcs {

struct Datagram {
  std::vector<uint8_t> data;
  std::string address;  // dotted IPv4 of the sender
  uint16_t port = 0;
};

class UdpLink {
 public:
  /// Binds `bind_address:bind_port` (port 0: any free port); throws std::runtime_error naming
  /// the address on failure.
  /// receive_buffer_bytes > 0 asks the kernel for that socket receive buffer (SO_RCVBUFFORCE
  /// when permitted, else SO_RCVBUF, capped by net.core.rmem_max); receive_buffer() tells what
  /// it gave.
  UdpLink(const std::string& bind_address, uint16_t bind_port, int receive_buffer_bytes = 0);
  ~UdpLink();
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  uint16_t local_port() const { return local_port_; }
  /// Sends one datagram; false (errno text in `error`) when the kernel refuses.
  bool send_to(const std::vector<uint8_t>& data, const std::string& address, uint16_t port, std::string* error = nullptr);
  /// Next waiting datagram, or nullopt when none is queued.
  std::optional<Datagram> receive();
  /// The socket's receive buffer as the kernel set it [bytes].
  int receive_buffer() const { return rcvbuf_; }
  /// Datagrams the kernel dropped because the receive buffer was full (SO_RXQ_OVFL), as of the
  /// last receive().
  uint64_t kernel_drops() const { return drops_; }

 private:
  int fd_ = -1;
  uint16_t local_port_ = 0;
  int rcvbuf_ = 0;
  uint64_t drops_ = 0;
};

/// Parses a dotted IPv4 address; throws std::invalid_argument naming it when malformed.
in_addr parse_ipv4(const std::string& address);

}  // namespace dsaa::gcs
