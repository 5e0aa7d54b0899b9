// Per-core parity (issue 16): truth -> RCS table -> radar scene -> radar model, through the
// radar_sim service (dsaa/sim/truth in, runtime::truth_from_msg, sim::radar_scene, RadarModel,
// the plot protocol on TCP out) and through the batch chain's path (pipeline::load_pipeline_config
// of a batch.yaml whose radar_sim source is the service's file, sim::radar_scene, RadarModel),
// fed the same truth samples of a chase. Every scan the service serves equals the batch's scan
// after the same wire encoding (radar::encode / StreamDecoder: the protocol's resolution),
// field by field, clutter plots included.
//
// Every truth sample must reach the service (the radar model's beam and random draws depend on
// the whole sequence): they are written reliably, the acknowledgements waited for.
#include <gtest/gtest.h>

#include <fastdds/dds/publisher/DataWriter.hpp>

#include <cmath>
#include <fstream>
#include <tuple>
#include <variant>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/pipeline/pipeline.hpp"
#include "dsaa/radar/protocol.hpp"
#include "dsaa/radar/tcp.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/runtime/truth_convert.hpp"
#include "dsaa/sim/engine.hpp"
#include "dsaa/sim/radar_truth.hpp"
#include "dsaa/sim/truth.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {

// A scan through the wire: what a client of the plot protocol reads.
radar::PlotBatch on_the_wire(const radar::PlotBatch& b) {
  radar::StreamDecoder d;
  const auto bytes = radar::encode(b, 1);
  d.feed(bytes.data(), bytes.size());
  auto r = d.next();
  if (!r || !std::holds_alternative<radar::Frame>(*r)) throw std::runtime_error("a batch scan does not encode");
  return std::get<radar::PlotBatch>(std::get<radar::Frame>(*r).message);
}

}  // namespace

TEST(RadarSimParity, ServiceAndBatchMakeTheSameScansOfTheSameTruth) {
  const std::string dir = itest::scratch_dir("radar_sim_parity");
  const int domain = itest::unique_domain(62);
  const int port = itest::unique_port(62);
  const uint64_t seed = 7;
  const auto rsim = itest::patched_config("radar_sim", dir, {{"radar_sim.listen_port", std::to_string(port)},
                                                              {"radar_sim.seed", std::to_string(seed)}});
  const pipeline::PipelineConfig batch_cfg = pipeline::load_pipeline_config(itest::batch_config(dir, {{"radar_sim", rsim}}));
  radar::RadarModel batch_model(batch_cfg.radar, seed);
  // A chased VLA, an airliner and a helicopter: the RCS table by aircraft type counts.
  const std::string enc_path = dir + "/three.yaml";
  std::ofstream(enc_path) << "encounter:\n  name: three\n  duration_s: 30\n"
                             "  origin: {lat_deg: 41.03, lon_deg: 13.94, alt_m: 0}\n  ground_alt_m: 120\n"
                             "  ownship:\n    name: FLARE\n    type: vla\n"
                             "    initial: {north_m: 0, east_m: 0, alt_m: 1000, speed_mps: 40, heading_deg: 90, climb_rate_mps: 0}\n"
                             "  intruders:\n"
                             "    - {name: VLA, type: vla, initial: {north_m: 15, east_m: 900, alt_m: 1015, speed_mps: 38, heading_deg: 90}}\n"
                             "    - {name: AIRLINER, type: airliner, initial: {north_m: 2500, east_m: 3500, alt_m: 1300, speed_mps: 120, heading_deg: 200}}\n"
                             "    - {name: HELI, type: helicopter, initial: {north_m: -300, east_m: 1400, alt_m: 900, speed_mps: 30, heading_deg: 60}}\n";
  const sim::Encounter enc = sim::load_encounter(enc_path);
  ASSERT_EQ(enc.intruders.size(), 3u);
  sim::ScenarioEngine engine(enc);
  const core::LocalNed frame(enc.origin);

  runtime::Participant probe("probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "dsaa_participant", {},
                             runtime::security_from_env("harness"));
  auto truth_w = probe.writer<msg::SimTruthPubSubType>("dsaa/sim/truth", "truth");
  auto svc = itest::start_service("radar_sim", rsim, domain, dir);

  // The plot stream: connected, and a status heartbeat heard (the server has the client).
  radar::TcpClient client;
  radar::StreamDecoder decoder;
  std::vector<radar::PlotBatch> served;
  bool status_heard = false;
  std::string err;
  auto read_some = [&] {
    uint8_t buf[65536];
    const long n = client.read(buf, sizeof buf, 20, err);
    if (n > 0) decoder.feed(buf, static_cast<std::size_t>(n));
    while (auto r = decoder.next()) {
      ASSERT_TRUE(std::holds_alternative<radar::Frame>(*r)) << std::get<radar::DecodeError>(*r).reason;
      const auto& msg = std::get<radar::Frame>(*r).message;
      if (std::holds_alternative<radar::PlotBatch>(msg))
        served.push_back(std::get<radar::PlotBatch>(msg));
      else
        status_heard = true;
    }
  };
  ASSERT_TRUE(itest::wait_until([&] { return client.connected() || client.connect("127.0.0.1", static_cast<uint16_t>(port), 200, err); }, 60s))
      << err << "\n" << itest::tail(dir + "/radar_sim.log");
  ASSERT_TRUE(itest::wait_until([&] {
    read_some();
    return status_heard;
  }, 30s)) << itest::tail(dir + "/radar_sim.log");
  ASSERT_TRUE(itest::wait_until([&] { return truth_w->matched_readers() > 0; }, 60s)) << itest::tail(dir + "/radar_sim.log");

  // 30 s of truth at 50 Hz: each sample to the service (acknowledged) and to the batch path.
  std::vector<radar::PlotBatch> expected;
  uint64_t bad = 0;
  int sent = 0;
  const double dt = 1.0 / batch_cfg.truth_rate_hz;
  while (!engine.finished()) {
    sim::TruthSample t = sim::truth_sample(enc, engine.step(dt), frame);
    msg::SimTruth m = runtime::truth_to_msg(t);
    ASSERT_TRUE(truth_w->publish(m));
    // Acknowledged before the writer's history (20 deep) could drop one unacknowledged; every
    // 15 samples, as a reliable writer heartbeats only every 0.2 s (deploy/qos).
    if (++sent % 15 == 0 || engine.finished()) {
      ASSERT_EQ(truth_w->raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(30, 0)),
                eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
          << "truth up to " << t.sim_time_s << " s not acknowledged\n" << itest::tail(dir + "/radar_sim.log");
    }
    // The batch path on the same truth.
    const auto scene = sim::radar_scene(t, batch_cfg.rcs, bad);
    ASSERT_TRUE(scene);
    if (auto scan = batch_model.update(*scene)) expected.push_back(on_the_wire(*scan));
    read_some();  // keep the socket drained
  }
  ASSERT_GE(expected.size(), 25u);
  ASSERT_TRUE(itest::wait_until([&] {
    read_some();
    return served.size() >= expected.size();
  }, 60s)) << served.size() << " of " << expected.size() << " scans served\n" << itest::tail(dir + "/radar_sim.log");
  ASSERT_EQ(served.size(), expected.size());

  std::size_t plots = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE("scan " + std::to_string(i));
    const radar::PlotBatch &a = served[i], &b = expected[i];
    EXPECT_EQ(a.scan_id, b.scan_id);
    EXPECT_EQ(a.scan_start_ns, b.scan_start_ns);
    EXPECT_EQ(a.scan_end_ns, b.scan_end_ns);
    ASSERT_EQ(a.plots.size(), b.plots.size());
    for (std::size_t j = 0; j < a.plots.size(); ++j) {
      const radar::Plot &p = a.plots[j], &q = b.plots[j];
      EXPECT_EQ(p.plot_id, q.plot_id);
      EXPECT_EQ(p.sample_time_ns, q.sample_time_ns);
      EXPECT_EQ(p.range_m, q.range_m);
      EXPECT_EQ(p.azimuth_rad, q.azimuth_rad);
      EXPECT_EQ(p.elevation_rad, q.elevation_rad);
      EXPECT_EQ(p.range_rate_mps, q.range_rate_mps);
      EXPECT_EQ(p.snr_db, q.snr_db);
      EXPECT_EQ(p.range_sigma_m, q.range_sigma_m);
      EXPECT_EQ(p.azimuth_sigma_rad, q.azimuth_sigma_rad);
      EXPECT_EQ(p.elevation_sigma_rad, q.elevation_sigma_rad);
      EXPECT_EQ(p.range_rate_sigma_mps, q.range_rate_sigma_mps);
    }
    plots += a.plots.size();
  }
  std::printf("radar_sim parity: %zu scans, %zu plots equal\n", expected.size(), plots);
  EXPECT_GE(plots, 40u) << "the chase should give plots of the intruders, not only empty scans";
  EXPECT_EQ(bad, 0u);
  EXPECT_TRUE(svc.running()) << itest::tail(dir + "/radar_sim.log");
}
