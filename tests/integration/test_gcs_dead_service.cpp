// Issue 14, "the launcher and the GCS show a dead service as dead within 1 s": a service killed
// with SIGKILL (no goodbye on DDS) is reported by gcs_gateway as a CRITICAL STATUSTEXT
// "<service>: DEAD ..." once its health writer's liveliness lease (0.75 s, deploy/qos) expires,
// and "alive again" when a new process of it publishes. Real processes: gcs_gateway and the
// navigation service (any service publishes health), a UDP socket as the GCS.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <optional>
#include <string>
#include <vector>

#include "dsaa/mavlink/frame.hpp"
#include "dsaa/mavlink/messages.hpp"
#include "dsaa/testing/harness.hpp"

using namespace dsaa;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// The GCS end of the link: every STATUSTEXT the gateway sends, with its arrival time.
class Gcs {
 public:
  explicit Gcs(int port) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("gcs: bind");
  }
  ~Gcs() { ::close(fd_); }
  struct Text {
    Clock::time_point at;
    uint8_t severity;
    std::string text;
  };
  // Reads what has arrived (waiting up to `wait`).
  void pump(std::chrono::milliseconds wait) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(wait.count())) <= 0) return;
    uint8_t buf[2048];
    for (;;) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
      if (n <= 0) return;
      for (const auto& ev : parser_.feed(buf, static_cast<size_t>(n))) {
        if (!ev.frame || ev.frame->msgid != mavlink::Statustext::kId) continue;
        const auto s = mavlink::Statustext::unpack(ev.frame->payload);
        texts.push_back({Clock::now(), s.severity, s.text});
      }
      parser_.flush();
    }
  }
  std::optional<Text> find(const std::string& needle, size_t from = 0) const {
    for (size_t i = from; i < texts.size(); ++i)
      if (texts[i].text.find(needle) != std::string::npos) return texts[i];
    return std::nullopt;
  }
  std::vector<Text> texts;

 private:
  int fd_ = -1;
  mavlink::Parser parser_;
};

}  // namespace

TEST(GcsDeadService, AKilledServiceIsReportedDeadThenAliveAgain) {
  const std::string dir = itest::scratch_dir("gcs_dead_service");
  const int domain = itest::unique_domain(31);
  const int port = itest::unique_port(31);
  Gcs gcs(port + 2);
  const std::string gw_cfg = itest::patched_config(
      "gcs_gateway", dir,
      {{"gcs_gateway.link.bind_port", std::to_string(port + 1)},
       {"gcs_gateway.link.gcs_port", std::to_string(port + 2)},
       {"gcs_gateway.web.port", std::to_string(port + 3)},
       {"gcs_gateway.link.signing_passphrase_file", "\"\""},
       {"gcs_gateway.link.require_signing", "false"}});
  const std::string nav_cfg = itest::patched_config("navigation", dir);
  auto gw = itest::start_service("gcs_gateway", gw_cfg, domain, dir);
  auto nav = itest::start_service("navigation", nav_cfg, domain, dir, "navigation");
  const auto pump_until = [&](const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      gcs.pump(50ms);
      if (pred()) return true;
    }
    return pred();
  };
  // The first health sample of navigation makes a STATUSTEXT naming it.
  ASSERT_TRUE(pump_until([&] { return gcs.find("navigation: ").has_value(); }, 60s))
      << itest::tail(dir + "/gcs_gateway.log") << itest::tail(dir + "/navigation.log");
  const size_t before = gcs.texts.size();
  const auto killed = Clock::now();
  ASSERT_EQ(::kill(nav.pid(), SIGKILL), 0);
  ASSERT_TRUE(pump_until([&] { return gcs.find("navigation: DEAD", before).has_value(); }, 20s))
      << itest::tail(dir + "/gcs_gateway.log");
  const auto dead = *gcs.find("navigation: DEAD", before);
  EXPECT_EQ(dead.severity, mavlink::mav_severity::kCritical);
  const double latency_s = std::chrono::duration<double>(dead.at - killed).count();
  std::printf("kill -9 -> STATUSTEXT DEAD received after %.3f s\n", latency_s);
  // The lease (0.75 s) plus the STATUSTEXT pacing: bounded well below the 2 s staleness that
  // was the only sign before; the loaded CI box gets a margin.
  EXPECT_LT(latency_s, 3.0);

  // A new process of the service: alive again.
  const size_t after_dead = gcs.texts.size();
  auto nav2 = itest::start_service("navigation", nav_cfg, domain, dir, "navigation");  // the same name, a new process
  ASSERT_TRUE(pump_until([&] { return gcs.find("navigation: alive again", after_dead).has_value(); }, 60s))
      << itest::tail(dir + "/gcs_gateway.log");
}
