// The real capture path over loopback: a DeviceServer (Aravis GV fake camera on 127.0.0.1)
// streams a known pattern, a CaptureClient receives it through GVCP/GVSP.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "dsaa/gige/capture_client.hpp"
#include "dsaa/gige/device_server.hpp"

using namespace dsaa;
using namespace dsaa::gige;

namespace {

// The pattern value of sensor pixel (x, y) in frame `id`: every pixel, row and frame differ.
uint16_t pattern(int x, int y, uint64_t id, PixelFormat f) {
  const uint32_t v = static_cast<uint32_t>(x * 7 + y * 13 + id * 31);
  return f == PixelFormat::Mono16 ? static_cast<uint16_t>(v & 0x3fff) : static_cast<uint16_t>(v & 0xff);
}

// Device clock running 1000 s ahead of the host clock (a free-running camera clock).
class OffsetClock final : public core::Clock {
 public:
  explicit OffsetClock(int64_t off) : off_(off) {}
  int64_t now_ns() const override { return sys_.now_ns() + off_; }

 private:
  core::SystemClock sys_;
  int64_t off_;
};

// A server whose source draws the pattern and records each frame's device stamp.
struct PatternServer {
  explicit PatternServer(ServerConfig c, const core::Clock& clock)
      : server(c,
               [this, f = c.pixel_format](const FrameRequest& r, uint8_t* data, std::size_t size) {
                 const std::size_t bpp = bytes_per_pixel(f);
                 ASSERT_EQ(size, static_cast<std::size_t>(r.width) * r.height * bpp);
                 for (int y = 0; y < r.height; ++y)
                   for (int x = 0; x < r.width; ++x) {
                     const uint16_t v = pattern(r.x + x, r.y + y, r.frame_id, f);
                     uint8_t* p = data + (static_cast<std::size_t>(y) * r.width + x) * bpp;
                     p[0] = static_cast<uint8_t>(v & 0xff);
                     if (bpp == 2) p[1] = static_cast<uint8_t>(v >> 8);  // little endian
                   }
                 std::lock_guard<std::mutex> lock(m);
                 stamps[r.frame_id] = r.device_time_ns;
               },
               clock) {}
  int64_t stamp(uint64_t id) {
    std::lock_guard<std::mutex> lock(m);
    auto it = stamps.find(id);
    return it == stamps.end() ? -1 : it->second;
  }
  std::mutex m;
  std::map<uint64_t, int64_t> stamps;
  DeviceServer server;
};

ServerConfig small_server(PixelFormat f, int w, int h) {
  ServerConfig c;
  c.address = "127.0.0.1";
  c.serial = "DSAATEST";
  c.width = w;
  c.height = h;
  c.pixel_format = f;
  c.frame_rate_hz = 30.0;
  c.exposure_s = 0.002;
  return c;
}

CaptureConfig client_for(PixelFormat f) {
  CaptureConfig c;
  c.device = "127.0.0.1";
  c.pixel_format = f;
  c.frame_rate_hz = 30.0;
  c.exposure_s = 0.002;
  return c;
}

// Counts pixels that differ from the pattern.
std::size_t mismatches(const Frame& fr) {
  const std::size_t bpp = bytes_per_pixel(fr.pixel_format);
  std::size_t bad = 0;
  for (int y = 0; y < fr.height; ++y)
    for (int x = 0; x < fr.width; ++x) {
      const uint8_t* p = fr.data + y * fr.step + x * bpp;
      const uint16_t got = bpp == 2 ? static_cast<uint16_t>(p[0] | (p[1] << 8)) : p[0];
      bad += got != pattern(fr.x + x, fr.y + y, fr.frame_id, fr.pixel_format);
    }
  return bad;
}

}  // namespace

TEST(GigeLoopback, Mono16RegionIsBitExactWithCountersAndStamps) {
  const int64_t device_ahead = 1000'000'000'000;  // 1000 s
  OffsetClock device_clock(device_ahead);
  core::SystemClock host;
  PatternServer ps(small_server(PixelFormat::Mono16, 320, 240), device_clock);

  CaptureConfig cc = client_for(PixelFormat::Mono16);
  cc.region = {16, 8, 64, 48};
  cc.device_clock = DeviceClock::FreeRunning;
  CaptureClient client(cc, host);
  client.connect();
  int delivered = 0;
  uint64_t last_id = 0;
  for (int i = 0; i < 60 && delivered < 10; ++i) {
    client.grab(
        [&](const Frame& f) {
          EXPECT_EQ(f.x, 16);
          EXPECT_EQ(f.y, 8);
          EXPECT_EQ(f.width, 64);
          EXPECT_EQ(f.height, 48);
          EXPECT_EQ(f.pixel_format, PixelFormat::Mono16);
          EXPECT_EQ(f.step, 128u);
          EXPECT_EQ(mismatches(f), 0u) << "frame " << f.frame_id;
          EXPECT_EQ(f.device_timestamp_ns, ps.stamp(f.frame_id)) << "frame " << f.frame_id;
          if (delivered > 0) {
            EXPECT_GT(f.frame_id, last_id);
          }
          // Mapped to host time: the estimated offset is the device's 1000 s lead plus the
          // smallest transit seen, which on loopback is well under 0.1 s.
          EXPECT_NEAR(static_cast<double>(f.receive_ns - f.device_time_host_ns), 0.0, 1e8);
          EXPECT_NEAR(static_cast<double>(f.device_timestamp_ns - f.device_time_host_ns),
                      static_cast<double>(device_ahead), 1e8);
          last_id = f.frame_id;
          ++delivered;
        },
        0.5);
  }
  EXPECT_EQ(delivered, 10);
  EXPECT_EQ(client.stats().frames, 10u);
  EXPECT_EQ(client.stats().link, LinkState::Streaming);
}

TEST(GigeLoopback, SourceMayStampTheTimeItsContentShows) {
  // A scene projector stamps each frame with the time of the scene it rendered.
  core::SystemClock clock;
  const int64_t scene_base = 42'000'000'000;
  DeviceServer server(small_server(PixelFormat::Mono8, 64, 48),
                      [&](FrameRequest& r, uint8_t* data, std::size_t size) {
                        std::memset(data, 7, size);
                        r.device_time_ns = scene_base + static_cast<int64_t>(r.frame_id) * 1000;
                      },
                      clock);
  CaptureConfig cc = client_for(PixelFormat::Mono8);
  cc.device_clock = DeviceClock::Synchronized;
  CaptureClient client(cc, clock);
  client.connect();
  int delivered = 0;
  for (int i = 0; i < 40 && delivered < 5; ++i)
    client.grab(
        [&](const Frame& f) {
          EXPECT_EQ(f.device_timestamp_ns, scene_base + static_cast<int64_t>(f.frame_id) * 1000);
          EXPECT_EQ(f.device_time_host_ns, f.device_timestamp_ns);  // synchronized: passed through
          ++delivered;
        },
        0.5);
  EXPECT_EQ(delivered, 5);
}

TEST(GigeLoopback, BayerFullFrameAtPanResolution) {
  core::SystemClock clock;
  ServerConfig sc = small_server(PixelFormat::BayerRG8, 1280, 960);
  sc.frame_rate_hz = 10.0;
  PatternServer ps(sc, clock);
  CaptureConfig cc = client_for(PixelFormat::BayerRG8);
  cc.frame_rate_hz = 10.0;
  CaptureClient client(cc, clock);
  client.connect();
  int delivered = 0;
  for (int i = 0; i < 30 && delivered < 3; ++i)
    client.grab(
        [&](const Frame& f) {
          EXPECT_EQ(f.width, 1280);
          EXPECT_EQ(f.height, 960);
          EXPECT_EQ(f.size, 1280u * 960u);
          EXPECT_EQ(mismatches(f), 0u);
          EXPECT_EQ(f.device_timestamp_ns, ps.stamp(f.frame_id));
          EXPECT_EQ(f.device_time_host_ns, f.device_timestamp_ns);  // synchronised device clock
          ++delivered;
        },
        1.0);
  EXPECT_EQ(delivered, 3);
}

TEST(GigeLoopback, ImpossiblePixelFormatFailsWithReason) {
  core::SystemClock clock;
  PatternServer ps(small_server(PixelFormat::Mono8, 64, 64), clock);
  CaptureClient client(client_for(PixelFormat::Mono16), clock);
  try {
    client.connect();
    FAIL() << "connect accepted Mono16 from a Mono8-only device";
  } catch (const CaptureConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pixel format Mono16 is not offered"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("offers: Mono8"), std::string::npos) << e.what();
  }
}

TEST(GigeLoopback, ImpossibleResolutionFailsWithReason) {
  core::SystemClock clock;
  PatternServer ps(small_server(PixelFormat::Mono8, 1280, 960), clock);
  CaptureConfig cc = client_for(PixelFormat::Mono8);
  cc.region = {0, 0, 2000, 960};
  CaptureClient client(cc, clock);
  try {
    client.connect();
    FAIL() << "connect accepted a 2000 px wide region on a 1280 px sensor";
  } catch (const CaptureConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit the sensor 1280x960"), std::string::npos)
        << e.what();
  }
}

TEST(GigeLoopback, BadServerSetupFailsWithReason) {
  core::SystemClock clock;
  auto source = [](const FrameRequest&, uint8_t*, std::size_t) {};
  ServerConfig c = small_server(PixelFormat::Mono8, 64, 64);
  c.address = "192.0.2.77";  // TEST-NET-1: never on an interface here
  try {
    DeviceServer s(c, source, clock);
    FAIL() << "server started on an address no interface has";
  } catch (const GigeError& e) {
    EXPECT_NE(std::string(e.what()).find("not assigned to any interface"), std::string::npos);
  }
  c = small_server(PixelFormat::Mono8, 4096, 64);
  EXPECT_THROW(DeviceServer(c, source, clock), GigeError);
  c = small_server(PixelFormat::Mono8, 64, 64);
  c.packet_loss = 1.0;
  EXPECT_THROW(DeviceServer(c, source, clock), GigeError);
  c.packet_loss = 0.0;
  DeviceServer first(c, source, clock);
  try {
    DeviceServer second(c, source, clock);
    FAIL() << "two devices on one address";
  } catch (const GigeError& e) {
    EXPECT_NE(std::string(e.what()).find("3956"), std::string::npos) << e.what();
  }
}

TEST(GigeLoopback, PacketLossMakesIncompleteFrames) {
  core::SystemClock clock;
  ServerConfig sc = small_server(PixelFormat::Mono8, 256, 64);  // 16 kB: about a dozen packets
  sc.packet_loss = 0.1;
  PatternServer ps(sc, clock);
  CaptureConfig cc = client_for(PixelFormat::Mono8);
  cc.packet_resend = false;
  cc.packet_timeout_s = 0.005;
  cc.frame_retention_s = 0.02;
  CaptureClient client(cc, clock);
  client.connect();
  std::size_t bad_pixels = 0;
  for (int i = 0; i < 120; ++i) client.grab([&](const Frame& f) { bad_pixels += mismatches(f); }, 0.2);
  const CaptureStats s = client.stats();
  // P(frame complete) = 0.9^(packets) with ~14 packets: about 23 % complete.
  EXPECT_GT(s.incomplete + s.missed, 20u) << "frames " << s.frames;
  EXPECT_GT(s.frames, 0u);
  EXPECT_EQ(bad_pixels, 0u);  // whatever is delivered as complete is exact
}

TEST(GigeLoopback, DeviceLossIsReportedAndCaptureRecovers) {
  core::SystemClock clock;
  ServerConfig sc = small_server(PixelFormat::Mono8, 64, 64);
  auto ps = std::make_unique<PatternServer>(sc, clock);
  CaptureConfig cc = client_for(PixelFormat::Mono8);
  cc.link_timeout_s = 0.5;
  cc.reconnect_initial_s = 0.1;
  cc.reconnect_max_s = 0.5;
  CaptureClient client(cc, clock);
  std::atomic<int> frames{0};
  client.start([&](const Frame&) { frames++; });
  auto wait_for = [&](auto pred) {
    for (int i = 0; i < 200 && !pred(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return pred();
  };
  ASSERT_TRUE(wait_for([&] { return frames >= 5; }));
  ps.reset();  // the device goes away
  ASSERT_TRUE(wait_for([&] { return client.stats().losses >= 1; }))
      << "frames " << frames << " incomplete " << client.stats().incomplete << " link "
      << to_string(client.stats().link) << " error " << client.stats().last_error;
  EXPECT_NE(client.stats().link, LinkState::Streaming);
  EXPECT_NE(client.stats().last_error.find("device lost"), std::string::npos);
  const int before = frames;
  ps = std::make_unique<PatternServer>(sc, clock);  // and comes back
  ASSERT_TRUE(wait_for([&] { return frames >= before + 5; }));
  EXPECT_EQ(client.stats().link, LinkState::Streaming);
  EXPECT_GE(client.stats().connects, 2u);
  client.stop();
}
