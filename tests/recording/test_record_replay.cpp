// Issue 8 section 2: a publisher at the system's full rates (truth 50 Hz, nav 50 Hz, tracks
// 10 Hz, EO requests and measurements 5 Hz, images 10 Hz) for a bounded time; the recorder
// process records; recorded counts equal published counts exactly, every sample decodes to
// what was sent; then dsaa-replay at 5x republishes and a subscriber counts the same numbers.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include "dsaa/recorder/bus_types.hpp"
#include "dsaa/recording/recording.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {
const std::string kQos = std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml";

/// Counts samples per topic and remembers each topic's sequence numbers.
struct Counter {
  std::mutex m;
  std::map<std::string, std::vector<uint64_t>> seqs;
  void add(const std::string& t, uint64_t seq) {
    std::lock_guard<std::mutex> l(m);
    seqs[t].push_back(seq);
  }
  size_t count(const std::string& t) {
    std::lock_guard<std::mutex> l(m);
    return seqs[t].size();
  }
};

template <typename PST>
std::shared_ptr<void> count_reader(runtime::Participant& p, const std::string& topic, const std::string& profile, Counter& c) {
  return p.reader<PST>(topic, profile, [&c, topic](const typename PST::type& s, const runtime::SampleMeta&) {
    c.add(topic, bus::header_fields(s.header()).seq);
  });
}
}  // namespace

TEST(RecordReplay, CountsPublishedRecordedReplayedMatch) {
  const std::string dir = itest::scratch_dir("record_replay");
  const int domain = itest::unique_domain(81);
  const std::string db = dir + "/recording.db";
  const auto cfg = itest::patched_config("recorder", dir, {{"recorder.path", db}, {"recorder.image_keep_every", "2"}, {"health.period_s", "0.2"}});
  auto rec = itest::start_service("recorder", cfg, domain, dir);

  runtime::Participant pub("publisher", domain, kQos, "dsaa_participant", {}, runtime::security_from_env("harness"));
  itest::HealthWatch health(pub);
  auto w_truth = pub.writer<msg::SimTruthPubSubType>("dsaa/sim/truth", "truth");
  auto w_nav = pub.writer<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast");
  auto w_tracks = pub.writer<msg::TrackListPubSubType>("dsaa/tracks", "state_reliable");
  auto w_req = pub.writer<msg::EoRequestPubSubType>("dsaa/eo/requests", "event_reliable");
  auto w_meas = pub.writer<msg::EoMeasurementPubSubType>("dsaa/eo/measurements", "event_reliable");
  auto w_img = pub.writer<msg::ImageThermalPubSubType>("dsaa/camera/ir_left/image", "image");
  ASSERT_TRUE(itest::wait_until([&] {
    return w_truth->matched_readers() > 0 && w_nav->matched_readers() > 0 && w_tracks->matched_readers() > 0 &&
           w_req->matched_readers() > 0 && w_meas->matched_readers() > 0 && w_img->matched_readers() > 0;
  }, 20s)) << itest::tail(dir + "/recorder.log");

  auto img = std::make_unique<msg::ImageThermal>();
  img->width(320);
  img->height(240);
  const auto publish_image = [&](int64_t t_ns, uint32_t frame_id, uint64_t seq) {
    // Image headers are plain (char source[32]): stamped here as the camera service does.
    img->header().sample_time_ns(t_ns);
    img->header().publish_time_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                      std::chrono::system_clock::now().time_since_epoch()).count());
    img->header().seq(seq);
    std::strncpy(img->header().source().data(), "camera.ir_left", 31);
    img->frame_id(frame_id);
    img->data()[0] = static_cast<uint8_t>(frame_id);
    return w_img->raw()->write(img.get());
  };
  // Matching is asymmetric: our writers have seen the recorder's readers, but a best-effort
  // sample is dropped (by design) until the recorder's readers have also seen our writers
  // (reliable ones are repaired). Warm-up samples (sample time -1, not counted) go out on the
  // best-effort topics until the recorder's health says it has received one of each.
  const std::string nav_rec = "rec." + runtime::topic_counter_name("dsaa/nav/state");
  const std::string img_c = runtime::topic_counter_name("dsaa/camera/ir_left/image");
  const auto images_in = [&] {
    return std::max(0LL, health.counter("recorder", "rec." + img_c)) + std::max(0LL, health.counter("recorder", "skip." + img_c));
  };
  ASSERT_TRUE(itest::wait_until([&] {
    msg::NavState warm;
    warm.header().sample_time_ns(-1);
    w_nav->publish(warm);
    publish_image(-1, 0xFFFFFFFFu, 0);
    return health.counter("recorder", nav_rec) > 0 && images_in() > 0;
  }, 20s)) << "the recorder never reported a best-effort sample\n" << itest::tail(dir + "/recorder.log");
  const long long nav_warm = health.counter("recorder", nav_rec), img_warm = images_in();

  // 4 s at 50 Hz ticks: truth and nav every tick, tracks every 5th, EO every 10th, images every 5th.
  const int ticks = 200;
  std::map<std::string, size_t> published;
  auto truth = std::make_unique<msg::SimTruth>();
  truth->intruders().resize(3);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < ticks; ++i) {
    const int64_t t_ns = static_cast<int64_t>(i) * 20'000'000;
    truth->header().sample_time_ns(t_ns);
    truth->sim_time_s(i * 0.02);
    truth->ownship().position_ned_m().x(i * 1.5);
    ASSERT_TRUE(w_truth->publish(*truth));
    ++published["dsaa/sim/truth"];
    msg::NavState nav;
    nav.header().sample_time_ns(t_ns);
    nav.heading_rad(0.001 * i);
    ASSERT_TRUE(w_nav->publish(nav));
    ++published["dsaa/nav/state"];
    if (i % 5 == 0) {
      msg::TrackList tl;
      tl.header().sample_time_ns(t_ns);
      tl.tracks().resize(2);
      tl.tracks()[0].track_id(static_cast<uint32_t>(i));
      ASSERT_TRUE(w_tracks->publish(tl));
      ++published["dsaa/tracks"];
      ASSERT_TRUE(publish_image(t_ns, static_cast<uint32_t>(i), published["dsaa/camera/ir_left/image"] + 1));
      ++published["dsaa/camera/ir_left/image"];
    }
    if (i % 10 == 0) {
      msg::EoRequest rq;
      rq.header().sample_time_ns(t_ns);
      rq.request_id(static_cast<uint64_t>(i));
      ASSERT_TRUE(w_req->publish(rq));
      ++published["dsaa/eo/requests"];
      msg::EoMeasurement ms;
      ms.header().sample_time_ns(t_ns);
      ms.request_id(static_cast<uint64_t>(i));
      ms.status(msg::EO_DETECTED);
      ms.azimuth_rad(0.01 * i);
      ASSERT_TRUE(w_meas->publish(ms));
      ++published["dsaa/eo/measurements"];
    }
    next += 20ms;
    std::this_thread::sleep_until(next);
  }
  // Reliable topics: every sample acknowledged by the recorder (a lost last sample is repaired
  // by the next 0.2 s heartbeat, docs/qos.md); best-effort ones: the recorder's counters.
  const std::vector<std::pair<std::string, eprosima::fastdds::dds::DataWriter*>> reliable = {
      {"dsaa/sim/truth", w_truth->raw()}, {"dsaa/tracks", w_tracks->raw()}, {"dsaa/eo/requests", w_req->raw()}, {"dsaa/eo/measurements", w_meas->raw()}};
  for (const auto& [topic, w] : reliable)
    EXPECT_EQ(w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(30.0)), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
        << topic << " not acknowledged by the recorder within 30 s";
  EXPECT_TRUE(itest::wait_until([&] {
    return health.counter("recorder", nav_rec) >= nav_warm + static_cast<long long>(published["dsaa/nav/state"]) &&
           images_in() >= img_warm + static_cast<long long>(published["dsaa/camera/ir_left/image"]);
  }, 20s)) << "best-effort samples still missing at the recorder: nav " << health.counter("recorder", nav_rec) << " of "
           << nav_warm << " + " << published["dsaa/nav/state"] << ", images " << images_in() << " of " << img_warm << " + "
           << published["dsaa/camera/ir_left/image"];
  ASSERT_TRUE(rec.running()) << itest::tail(dir + "/recorder.log");
  EXPECT_EQ(rec.stop(std::chrono::milliseconds(10000)), 0) << itest::tail(dir + "/recorder.log");

  // Recorded == published, exactly (reliable topics by protocol; best-effort nav and images on
  // loopback too), warm-ups aside; images decimated 1 in 2 by arrival: the kept frames are every
  // second one (frame ids 10 apart), starting at the first or the second.
  recording::Reader r(db);
  const auto recorded = [&](const std::string& topic) {
    std::vector<recording::Sample> v;
    r.for_each({{topic}, recording::Query::Order::Publish}, [&](const recording::Sample& s) {
      if (s.sample_time_ns >= 0) v.push_back(s);
      return true;
    });
    return v;
  };
  for (const auto& [topic, n] : published) {
    if (topic == "dsaa/camera/ir_left/image") continue;
    EXPECT_EQ(recorded(topic).size(), n) << topic;
  }
  {
    const auto kept = recorded("dsaa/camera/ir_left/image");
    const size_t n = published["dsaa/camera/ir_left/image"];
    ASSERT_FALSE(kept.empty());
    const int64_t first = kept.front().sample_time_ns;  // frame i is stamped i * 20 ms
    EXPECT_TRUE(first == 0 || first == 5 * 20'000'000) << first;
    EXPECT_EQ(kept.size(), first == 0 ? (n + 1) / 2 : n / 2);
    for (size_t k = 1; k < kept.size(); ++k) EXPECT_EQ(kept[k].sample_time_ns - kept[k - 1].sample_time_ns, 10 * 20'000'000) << k;
  }
  EXPECT_EQ(r.topic("dsaa/sim/truth")->type_name, "dsaa::msg::SimTruth");
  EXPECT_EQ(r.topic("dsaa/sim/truth")->qos_profile, "truth");
  // Every truth sample decodes to what was published, in order.
  msg::SimTruthPubSubType tt;
  uint64_t k = 0;
  r.for_each({{"dsaa/sim/truth"}, recording::Query::Order::Publish}, [&](const recording::Sample& s) {
    msg::SimTruth t;
    EXPECT_TRUE(bus::deserialize(tt, s.payload, t));
    EXPECT_EQ(t.header().seq(), k + 1);
    EXPECT_EQ(s.seq, k + 1);
    EXPECT_EQ(s.source, "publisher");
    EXPECT_EQ(s.sample_time_ns, static_cast<int64_t>(k) * 20'000'000);
    EXPECT_DOUBLE_EQ(t.ownship().position_ned_m().x(), k * 1.5);
    EXPECT_EQ(t.intruders().size(), 3u);
    EXPECT_GE(s.receive_time_ns, s.publish_time_ns);
    ++k;
    return true;
  });
  EXPECT_EQ(k, published["dsaa/sim/truth"]);
  // A corrupted payload is refused, not crashed on.
  msg::SimTruth junk;
  EXPECT_FALSE(bus::deserialize(tt, std::vector<uint8_t>{0, 1, 0, 0, 5}, junk));

  // Replay at 5x; a subscriber counts.
  runtime::Participant sub("counter", domain, kQos, "dsaa_participant", {}, runtime::security_from_env("harness"));
  Counter c;
  std::vector<std::shared_ptr<void>> readers = {
      count_reader<msg::SimTruthPubSubType>(sub, "dsaa/sim/truth", "recorder", c),
      count_reader<msg::NavStatePubSubType>(sub, "dsaa/nav/state", "recorder_best_effort", c),
      count_reader<msg::TrackListPubSubType>(sub, "dsaa/tracks", "recorder", c),
      count_reader<msg::EoRequestPubSubType>(sub, "dsaa/eo/requests", "recorder", c),
      count_reader<msg::EoMeasurementPubSubType>(sub, "dsaa/eo/measurements", "recorder", c),
      count_reader<msg::ImageThermalPubSubType>(sub, "dsaa/camera/ir_left/image", "recorder_best_effort", c)};
  const auto rcfg = itest::patched_config("replay", dir, {{"replay.wait_for_readers", "1"}, {"replay.start_delay_s", "1.0"}});
  auto rp = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-replay", "--recording", db, "--rate", "5",
                                          "--config", rcfg, "--domain", std::to_string(domain)},
                                         dir + "/replay.log");
  const auto code = rp.wait_for(60s);
  ASSERT_TRUE(code.has_value()) << itest::tail(dir + "/replay.log");
  EXPECT_EQ(*code, 0) << itest::tail(dir + "/replay.log");
  itest::wait_until([&] { return c.count("dsaa/nav/state") >= r.count("dsaa/nav/state"); }, 10s);
  for (const auto& [topic, n] : published) EXPECT_EQ(c.count(topic), r.count(topic)) << topic;
  // The replayed headers are the recorded ones: truth seq 1..N in order.
  std::lock_guard<std::mutex> l(c.m);
  const auto& s = c.seqs["dsaa/sim/truth"];
  for (size_t i = 0; i < s.size(); ++i) ASSERT_EQ(s[i], i + 1);
}

TEST(RecordReplay, ReplayOfMissingOrCorruptRecordingFailsWithReason) {
  const std::string dir = itest::scratch_dir("record_replay_bad");
  const auto rcfg = itest::patched_config("replay", dir);
  auto rp = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-replay", "--recording", dir + "/nope.db",
                                          "--config", rcfg, "--domain", std::to_string(itest::unique_domain(82))},
                                         dir + "/replay_missing.log");
  const auto code = rp.wait_for(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);
  EXPECT_NE(itest::tail(dir + "/replay_missing.log").find("recording not found"), std::string::npos)
      << itest::tail(dir + "/replay_missing.log");
  auto rp2 = runtime::ChildProcess::spawn({std::string(DSAA_BIN_DIR) + "/dsaa-replay", "--rate", "abc"}, dir + "/replay_args.log");
  const auto code2 = rp2.wait_for(10s);
  ASSERT_TRUE(code2.has_value());
  EXPECT_EQ(*code2, 2);
  EXPECT_NE(itest::tail(dir + "/replay_args.log").find("--rate"), std::string::npos);
}
