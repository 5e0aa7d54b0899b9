// SocketCAN round trips through the kernel (vcan). Needs AF_CAN and the interface named by
// DSAA_CAN_IF (default vcan0): tests/can_vm runs this inside a VM; elsewhere it skips.
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>

#include <chrono>
#include <cstdlib>
#include <random>

#include "dsaa/can/socket.hpp"

using namespace dsaa::can;

namespace {

std::string iface() {
  const char* e = std::getenv("DSAA_CAN_IF");
  return e ? e : "vcan0";
}

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

class CanSocketTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!af_can_available(&why)) GTEST_SKIP() << "this kernel has no AF_CAN (" << why << "); tests/can_vm runs this test in a VM";
  }
  // Receives the next data frame within 2 s.
  static bool next(CanLink& l, RxFrame& r) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (std::chrono::steady_clock::now() < until)
      if (l.receive(r, 100) == CanLink::Rx::kFrame) return true;
    return false;
  }
};

}  // namespace

TEST_F(CanSocketTest, EveryMessageRoundTripsBitExactThroughTheKernel) {
  CanLink tx({iface(), {}, false, 0.1});
  CanLink rx({iface(), {}, true, 0.1});
  RxFrame r;
  ASSERT_EQ(rx.receive(r, 10), CanLink::Rx::kTimeout) << rx.last_error();  // opens
  std::mt19937 rng(5);
  int n = 0;
  for (const auto& f : catalogue()) {
    for (int k = 0; k < 20; ++k) {
      Values v{};
      for (size_t i = 0; i + 2 < f.signals.size(); ++i)
        v[i] = std::uniform_real_distribution<double>(f.signals[i].min, f.signals[i].max)(rng);
      Frame out;
      ASSERT_EQ(encode(f, v, static_cast<uint8_t>(k), out), "");
      std::string err;
      const int64_t t0 = now_ns();
      ASSERT_TRUE(tx.send(out, err)) << err;
      ASSERT_TRUE(next(rx, r)) << f.name;
      EXPECT_FALSE(r.error);
      EXPECT_EQ(r.frame.id, out.id);
      EXPECT_EQ(r.frame.dlc, 8);
      EXPECT_EQ(r.frame.data, out.data) << f.name;
      EXPECT_GE(r.rx_time_ns, t0 - 1'000'000) << "kernel timestamp";
      EXPECT_LE(r.rx_time_ns, now_ns());
      const Decoded d = decode(r.frame);
      EXPECT_EQ(d.reject, Reject::kNone) << d.detail;
      ++n;
    }
  }
  EXPECT_EQ(n, static_cast<int>(catalogue().size()) * 20);
}

TEST_F(CanSocketTest, FiltersPassOnlyTheConfiguredRange) {
  CanLink tx({iface(), {}, false, 0.1});
  CanLink rx({iface(), {{0x100, 0x700}}, false, 0.1});
  RxFrame r;
  ASSERT_EQ(rx.receive(r, 10), CanLink::Rx::kTimeout) << rx.last_error();
  Frame cmd, nav;
  ASSERT_EQ(encode(*find_frame(id::kDaaStatus), {}, 0, cmd), "");
  ASSERT_EQ(encode(*find_frame(id::kNavVel), {}, 0, nav), "");
  std::string err;
  ASSERT_TRUE(tx.send(cmd, err)) << err;
  ASSERT_TRUE(tx.send(nav, err)) << err;
  ASSERT_TRUE(next(rx, r));
  EXPECT_EQ(r.frame.id, id::kNavVel);  // the status frame (0x090) was filtered by the kernel
}

TEST_F(CanSocketTest, BusOffErrorFrameClosesAndTheLinkReconnects) {
  CanLink tx({iface(), {}, false, 0.1});
  CanLink rx({iface(), {}, true, 0.1});
  RxFrame r;
  ASSERT_EQ(rx.receive(r, 10), CanLink::Rx::kTimeout) << rx.last_error();
  // An error frame carries CAN_ERR_FLAG and its class in the identifier; vcan forwards one
  // written by a raw socket as a controller would report it.
  Frame e;
  e.id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  e.dlc = 8;
  std::string err;
  ASSERT_TRUE(tx.send(e, err)) << err;
  ASSERT_TRUE(next(rx, r));
  EXPECT_TRUE(r.error);
  EXPECT_TRUE(r.bus_off);
  EXPECT_FALSE(rx.up()) << "bus-off closes the socket";
  // It reopens by itself and receives again.
  Frame nav;
  ASSERT_EQ(encode(*find_frame(id::kNavVel), {}, 0, nav), "");
  bool got = false;
  for (int i = 0; i < 50 && !got; ++i) {
    if (rx.up()) {
      ASSERT_TRUE(tx.send(nav, err)) << err;
      got = next(rx, r) && !r.error;
    } else {
      rx.receive(r, 50);
    }
  }
  EXPECT_TRUE(got);
  EXPECT_EQ(rx.reconnects(), 1u);
}

TEST_F(CanSocketTest, InterfaceDownClosesTheLinkAndItReopensWhenUp) {
  const std::string ifc = iface();
  CanLink rx({ifc, {}, true, 0.05});
  RxFrame r;
  ASSERT_EQ(rx.receive(r, 10), CanLink::Rx::kTimeout) << rx.last_error();
  ASSERT_TRUE(rx.up());
  ASSERT_EQ(std::system(("ip link set " + ifc + " down").c_str()), 0) << "needs root (the VM's init)";
  CanLink::Rx got = CanLink::Rx::kTimeout;
  for (int i = 0; i < 40 && got != CanLink::Rx::kDown; ++i) got = rx.receive(r, 50);
  EXPECT_EQ(got, CanLink::Rx::kDown);
  EXPECT_NE(rx.last_error().find("down"), std::string::npos) << rx.last_error();
  // Reopening fails while the interface is down, and says why.
  EXPECT_EQ(rx.receive(r, 100), CanLink::Rx::kDown);
  EXPECT_EQ(rx.last_error(), "interface " + ifc + " is down");
  ASSERT_EQ(std::system(("ip link set " + ifc + " up").c_str()), 0);
  for (int i = 0; i < 40 && !rx.up(); ++i) rx.receive(r, 50);
  EXPECT_TRUE(rx.up()) << rx.last_error();
  EXPECT_EQ(rx.reconnects(), 1u);
  CanLink tx({ifc, {}, false, 0.05});
  Frame nav;
  ASSERT_EQ(encode(*find_frame(id::kNavVel), {}, 0, nav), "");
  std::string err;
  ASSERT_TRUE(tx.send(nav, err)) << err;
  ASSERT_TRUE(next(rx, r));
  EXPECT_EQ(r.frame.id, id::kNavVel);
}
