#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/radar/protocol.hpp"
#include "dsaa/radar/tcp.hpp"

using namespace dsaa::radar;

// 0.2, 0.4, 0.8, 1.6, 3.2, then capped at 5; reset goes back to 0.2.
TEST(RadarTcp, BackoffDoublesToCap) {
  Backoff b(0.2, 5.0, 2.0);
  const double expect[] = {0.2, 0.4, 0.8, 1.6, 3.2, 5.0, 5.0};
  for (double e : expect) EXPECT_NEAR(b.next_delay_s(), e, 1e-12);
  b.reset();
  EXPECT_NEAR(b.next_delay_s(), 0.2, 1e-12);
  EXPECT_THROW(Backoff(0, 1, 2), std::invalid_argument);
  EXPECT_THROW(Backoff(1, 0.5, 2), std::invalid_argument);
  EXPECT_THROW(Backoff(1, 2, 0.5), std::invalid_argument);
  EXPECT_THROW(Backoff(std::nan(""), 2, 2), std::invalid_argument);
}

TEST(RadarTcp, ConnectRefusedReportsReason) {
  uint16_t port;
  {
    TcpServer probe("127.0.0.1", 0);
    port = probe.port();
  }
  TcpClient c;
  std::string err;
  EXPECT_FALSE(c.connect("127.0.0.1", port, 500, err));
  EXPECT_NE(err.find("refused"), std::string::npos) << err;
  EXPECT_FALSE(c.connected());
  EXPECT_FALSE(c.connect("no.such.host.invalid", port, 500, err));
  EXPECT_FALSE(err.empty());
  uint8_t b[4];
  EXPECT_EQ(c.read(b, 4, 10, err), -1);
}

TEST(RadarTcp, BindFailureThrowsWithAddress) {
  TcpServer a("127.0.0.1", 0);
  try {
    TcpServer b("127.0.0.1", a.port());
    FAIL() << "second bind on the same port succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(a.port())), std::string::npos) << e.what();
  }
  EXPECT_THROW(TcpServer("not an address", 0), std::runtime_error);
}

// Frames broadcast by the server arrive intact at two clients; a closed client is dropped
// and the server goes on.
TEST(RadarTcp, BroadcastToClientsAndDropClosed) {
  TcpServer server("127.0.0.1", 0);
  TcpClient a, b;
  std::string err;
  ASSERT_TRUE(a.connect("127.0.0.1", server.port(), 1000, err)) << err;
  ASSERT_TRUE(b.connect("127.0.0.1", server.port(), 1000, err)) << err;
  for (int i = 0; i < 100 && server.client_count() < 2; ++i) server.poll(10);
  ASSERT_EQ(server.client_count(), 2u);

  Status st;
  st.radar_time_ns = 5;
  st.state = RadarState::Scanning;
  st.scan_period_s = 1;
  const auto frame = encode(st, 77);
  server.broadcast(frame);
  for (TcpClient* c : {&a, &b}) {
    StreamDecoder d;
    uint8_t buf[256];
    std::optional<StreamDecoder::Result> r;
    for (int i = 0; i < 50 && !r; ++i) {
      const long n = c->read(buf, sizeof buf, 20, err);
      ASSERT_GE(n, 0) << err;
      d.feed(buf, static_cast<std::size_t>(n));
      r = d.next();
    }
    ASSERT_TRUE(r.has_value());
    ASSERT_TRUE(std::holds_alternative<Frame>(*r));
    EXPECT_EQ(std::get<Frame>(*r).sequence, 77u);
  }
  a.close();
  for (int i = 0; i < 100 && server.client_count() > 1; ++i) {
    server.broadcast(frame);
    server.poll(10);
  }
  EXPECT_EQ(server.client_count(), 1u);
  EXPECT_GE(server.clients_dropped(), 1u);
  // Server closing the connection: the client sees -1 with a reason.
  server.disconnect_all();
  long n = 0;
  uint8_t buf[256];
  for (int i = 0; i < 100 && n >= 0; ++i) n = b.read(buf, sizeof buf, 20, err);
  EXPECT_EQ(n, -1);
  EXPECT_FALSE(b.connected());
}

// A client that never reads is dropped once its queue passes the limit (the server never blocks).
TEST(RadarTcp, SlowClientDropped) {
  TcpServer server("127.0.0.1", 0, 64 * 1024);
  TcpClient c;
  std::string err;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 1000, err)) << err;
  for (int i = 0; i < 100 && server.client_count() < 1; ++i) server.poll(10);
  ASSERT_EQ(server.client_count(), 1u);
  const std::vector<uint8_t> chunk(32 * 1024, 0xAB);
  for (int i = 0; i < 2000 && server.client_count() > 0; ++i) server.broadcast(chunk);
  EXPECT_EQ(server.client_count(), 0u);
  EXPECT_EQ(server.clients_dropped(), 1u);
}
