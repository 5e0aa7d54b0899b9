#include "dsaa/can/socket.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

namespace dsaa::can {

namespace {

int64_t mono_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}
std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

}  // namespace

bool af_can_available(std::string* why) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    if (why) *why = errno_text("socket(PF_CAN, SOCK_RAW, CAN_RAW)");
    return false;
  }
  ::close(fd);
  return true;
}

CanLink::CanLink(LinkOptions o) : o_(std::move(o)) {}
CanLink::~CanLink() {
  std::lock_guard<std::mutex> l(m_);
  if (fd_ >= 0) ::close(fd_);
}

bool CanLink::up() const {
  std::lock_guard<std::mutex> l(m_);
  return fd_ >= 0;
}

std::string CanLink::last_error() const {
  std::lock_guard<std::mutex> l(m_);
  return last_error_;
}

void CanLink::close_locked(const std::string& why) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  last_error_ = why;
  next_attempt_ns_ = mono_ns() + static_cast<int64_t>(o_.reconnect_s * 1e9);
}

bool CanLink::try_open() {
  std::lock_guard<std::mutex> l(m_);
  if (fd_ >= 0) return true;
  if (mono_ns() < next_attempt_ns_) return false;
  next_attempt_ns_ = mono_ns() + static_cast<int64_t>(o_.reconnect_s * 1e9);
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    last_error_ = errno_text("socket(PF_CAN)");
    return false;
  }
  auto fail = [&](const std::string& e) {
    ::close(fd);
    last_error_ = e;
    return false;
  };
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, o_.interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) return fail(errno_text(("interface " + o_.interface).c_str()));
  const int ifindex = ifr.ifr_ifindex;
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) return fail(errno_text("SIOCGIFFLAGS"));
  if (!(ifr.ifr_flags & IFF_UP)) return fail("interface " + o_.interface + " is down");
  std::vector<can_filter> f;
  for (const auto& x : o_.filters) f.push_back(can_filter{x.id, x.mask | CAN_EFF_FLAG | CAN_RTR_FLAG});
  if (!f.empty() &&
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, f.data(), static_cast<socklen_t>(f.size() * sizeof(can_filter))) < 0)
    return fail(errno_text("CAN_RAW_FILTER"));
  if (o_.error_frames) {
    const can_err_mask_t em = CAN_ERR_MASK;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof em) < 0) return fail(errno_text("CAN_RAW_ERR_FILTER"));
  }
  const int one = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) < 0) return fail(errno_text("SO_TIMESTAMPNS"));
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return fail(errno_text("bind"));
  fd_ = fd;
  if (opens_++ > 0) ++reconnects_;
  last_error_.clear();
  return true;
}

CanLink::Rx CanLink::receive(RxFrame& out, int timeout_ms) {
  if (!try_open()) {
    // Down: wait out (part of) the timeout so callers do not spin.
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min<int>(timeout_ms, static_cast<int>(o_.reconnect_s * 1000))));
    return try_open() ? Rx::kTimeout : Rx::kDown;
  }
  int fd;
  {
    std::lock_guard<std::mutex> l(m_);
    fd = fd_;
  }
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r == 0) return Rx::kTimeout;
  if (r < 0) {
    if (errno == EINTR) return Rx::kTimeout;
    std::lock_guard<std::mutex> l(m_);
    close_locked(errno_text("poll"));
    return Rx::kDown;
  }
  can_frame cf{};
  iovec iov{&cf, sizeof cf};
  alignas(cmsghdr) char ctrl[CMSG_SPACE(sizeof(timespec)) * 2];
  msghdr mh{};
  mh.msg_iov = &iov;
  mh.msg_iovlen = 1;
  mh.msg_control = ctrl;
  mh.msg_controllen = sizeof ctrl;
  const ssize_t n = ::recvmsg(fd, &mh, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return Rx::kTimeout;
    std::lock_guard<std::mutex> l(m_);
    close_locked(errno_text(("receive on " + o_.interface).c_str()));  // ENETDOWN, ENODEV, ...
    return Rx::kDown;
  }
  if (static_cast<size_t>(n) < sizeof(can_frame)) {
    // A CAN FD frame (or a short read) on a classic socket cannot happen; treat as format.
    out = RxFrame{};
    out.frame.dlc = 0xFF;
    return Rx::kFrame;
  }
  out = RxFrame{};
  out.rx_time_ns = wall_ns();
  for (cmsghdr* c = CMSG_FIRSTHDR(&mh); c; c = CMSG_NXTHDR(&mh, c))
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      out.rx_time_ns = static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
    }
  out.frame.extended = cf.can_id & CAN_EFF_FLAG;
  out.frame.remote = cf.can_id & CAN_RTR_FLAG;
  out.frame.id = cf.can_id & (out.frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out.frame.dlc = cf.can_dlc;
  std::memcpy(out.frame.data.data(), cf.data, 8);
  if (cf.can_id & CAN_ERR_FLAG) {
    out.error = true;
    out.error_class = cf.can_id & CAN_ERR_MASK;
    out.bus_off = out.error_class & CAN_ERR_BUSOFF;
    if (out.bus_off) {
      std::lock_guard<std::mutex> l(m_);
      close_locked("bus-off on " + o_.interface);
    }
  }
  return Rx::kFrame;
}

bool CanLink::send(const Frame& f, std::string& err) {
  if (!try_open()) {
    err = "link down: " + last_error();
    return false;
  }
  can_frame cf{};
  cf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0) | (f.remote ? CAN_RTR_FLAG : 0);
  cf.can_dlc = f.dlc;
  std::memcpy(cf.data, f.data.data(), 8);
  std::lock_guard<std::mutex> l(m_);
  if (fd_ < 0) {
    err = "link down: " + last_error_;
    return false;
  }
  const ssize_t n = ::write(fd_, &cf, sizeof cf);
  if (n == static_cast<ssize_t>(sizeof cf)) return true;
  err = errno_text(("send on " + o_.interface).c_str());
  if (errno == ENETDOWN || errno == ENODEV || errno == ENXIO) close_locked(err);
  return false;
}

}  // namespace dsaa::can
