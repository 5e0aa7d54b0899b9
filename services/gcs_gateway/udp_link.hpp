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
  UdpLink(const std::string& bind_address, uint16_t bind_port);
  ~UdpLink();
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  uint16_t local_port() const { return local_port_; }
  /// Sends one datagram; false (errno text in `error`) when the kernel refuses.
  bool send_to(const std::vector<uint8_t>& data, const std::string& address, uint16_t port, std::string* error = nullptr);
  /// Next waiting datagram, or nullopt when none is queued.
  std::optional<Datagram> receive();

 private:
  int fd_ = -1;
  uint16_t local_port_ = 0;
};

/// Parses a dotted IPv4 address; throws std::invalid_argument naming it when malformed.
in_addr parse_ipv4(const std::string& address);

}  // namespace dsaa::gcs
