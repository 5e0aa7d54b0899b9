// Per-core parity (issue 16): navigation and radar scans -> tracker input -> tracks, through the
// fusion service (dsaa/nav/state and dsaa/radar/plots in, NavState -> NavSample with the
// specific force to NED + g, RadarScan -> RadarScanInput, tracking::Tracker, dsaa/tracks out)
// and through the batch chain's path (pipeline::nav_sample, pipeline::scan_input, the tracker of
// pipeline::load_pipeline_config on a batch.yaml whose fusion source is the service's file),
// fed the same navigation solutions and scans of a chase (the navigation error model and the
// radar model on the truth, as dsaa-batch makes them; on the bus as the navigation and radar
// services write them: runtime::nav_state_to_msg, runtime::scan_to_msg). Every track list the service publishes
// equals the batch tracker's report at that time: status, the 9 states and their covariance,
// the BRF figures and the counts, to the bit; only the track ids are offset (the service's
// first id is its wall clock in ms, so a restarted fusion never reuses one).
//
// Each navigation sample is published until a track list at its time is heard (the service then
// has it); a scan goes out after the navigation that covers it. The scans arrive on their own
// topic: a track list reflects the scans published so far or fewer, so each list is compared
// with the batch after as many scans as make it match, never fewer than the last list's.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <optional>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/pipeline/pipeline.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/runtime/sensor_convert.hpp"
#include "dsaa/sim/engine.hpp"
#include "dsaa/sim/nav_errors.hpp"
#include "dsaa/sim/radar_truth.hpp"
#include "dsaa/sim/truth.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa/tracking/tracker.hpp"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/Radar.h"
#include "dsaa_msgs/RadarPubSubTypes.h"
#include "dsaa_msgs/Tracks.h"
#include "dsaa_msgs/TracksPubSubTypes.h"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {



struct Step {
  int64_t t_ns;
  sim::NavSolution nav;
  std::optional<radar::PlotBatch> scan;  // a scan that ended by this step
};

// The batch tracker's live tracks at step k after the first n scans (each after the navigation
// of its step).
std::vector<tracking::TrackReport> batch_tracks(const tracking::TrackerConfig& cfg, const std::vector<Step>& steps,
                                                std::size_t k, std::size_t n) {
  tracking::Tracker tr(cfg);
  std::size_t scans = 0;
  for (std::size_t i = 0; i <= k; ++i) {
    tr.add_nav(pipeline::nav_sample(steps[i].t_ns, steps[i].nav));
    if (steps[i].scan && scans < n) {
      tr.process_scan(pipeline::scan_input(*steps[i].scan));
      ++scans;
    }
  }
  std::vector<tracking::TrackReport> out;
  for (auto& r : tr.report(steps[k].t_ns))
    if (r.status != tracking::TrackStatus::Deleted) out.push_back(std::move(r));
  return out;
}

// Whether the service's live tracks are the batch's (ids offset by `id_offset`, set from the
// first non-empty list), field by field.
bool same(const msg::TrackList& l, const std::vector<tracking::TrackReport>& b, std::optional<int64_t>& id_offset,
          std::string& why) {
  std::vector<const msg::Track*> live;
  for (const auto& t : l.tracks())
    if (t.status() != msg::TRACK_DELETED) live.push_back(&t);
  if (live.size() != b.size()) {
    why = std::to_string(live.size()) + " live tracks vs " + std::to_string(b.size());
    return false;
  }
  std::optional<int64_t> off = id_offset;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const msg::Track& s = *live[i];
    const tracking::TrackReport& r = b[i];
    const std::string n = "track " + std::to_string(i) + ": ";
    const int64_t d = int64_t(s.track_id()) - int64_t(r.id);
    if (off && *off != d) return why = n + "id " + std::to_string(s.track_id()) + " not the batch's " + std::to_string(r.id) + " offset alike", false;
    off = d;
    if (s.status() != runtime::to_msg(r.status)) return why = n + "status", false;
    for (int j = 0; j < 9; ++j) {
      if (s.state_ned()[std::size_t(j)] != r.state.x(j)) return why = n + "state " + std::to_string(j), false;
      for (int q = 0; q < 9; ++q)
        if (s.covariance_ned()[std::size_t(9 * j + q)] != r.state.P(j, q)) return why = n + "covariance", false;
    }
    if (s.range_m() != r.range_m || s.azimuth_rad() != r.azimuth_rad || s.elevation_rad() != r.elevation_rad)
      return why = n + "range or angles", false;
    if (!(s.range_rate_mps() == r.range_rate_mps || (std::isnan(s.range_rate_mps()) && std::isnan(r.range_rate_mps))))
      return why = n + "range rate", false;
    if (s.range_sigma_m() != r.range_sigma_m || s.azimuth_sigma_rad() != r.azimuth_sigma_rad ||
        s.elevation_sigma_rad() != r.elevation_sigma_rad)
      return why = n + "sigmas", false;
    if (s.last_radar_update_ns() != r.last_radar_ns || s.radar_updates() != r.radar_updates ||
        s.consecutive_misses() != r.consecutive_misses || s.created_ns() != r.created_ns)
      return why = n + "radar update times or counts", false;
  }
  id_offset = off;
  return true;
}

}  // namespace

// The service instance's name: its samples' header source (a test of another session may share
// the DDS domain).
const std::string kName = "fusion_parity";

TEST(FusionParity, ServiceAndBatchTrackAlikeOnTheSameNavigationAndScans) {
  const std::string dir = itest::scratch_dir("fusion_parity");
  const int domain = itest::unique_domain(63);
  const auto fus = itest::patched_config("fusion", dir, {{"fusion.max_nav_age_s", "10"}});
  const pipeline::PipelineConfig cfg = pipeline::load_pipeline_config(itest::batch_config(dir, {{"fusion", fus}}));

  // The inputs: 30 s of a chase at 5 Hz, navigation and radar as dsaa-batch makes them.
  const sim::Encounter enc = sim::load_encounter(itest::chase_encounter(dir, 30, 900, 37));
  sim::ScenarioEngine engine(enc);
  const core::LocalNed frame(enc.origin);
  sim::NavErrorModel nav_model(cfg.nav, 11);
  radar::RadarModel radar_model(cfg.radar, 12);
  std::vector<Step> steps;
  const double dt = 0.2;
  uint64_t bad = 0;
  for (int k = 1; !engine.finished(); ++k) {
    const sim::Snapshot snap = engine.step(dt);
    Step s;
    s.t_ns = int64_t(k) * 200'000'000;
    s.nav = sim::form_solution(nav_model.measure(snap.ownship, k == 1 ? 0.0 : dt), frame, cfg.nav.magnetic_declination_rad);
    sim::TruthSample truth = sim::truth_sample(enc, snap, frame);
    truth.t_ns = s.t_ns;
    s.scan = radar_model.update(*sim::radar_scene(truth, cfg.rcs, bad));
    steps.push_back(std::move(s));
  }

  runtime::Participant probe("probe", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml", "dsaa_participant", {},
                             runtime::security_from_env("harness"));
  std::mutex m;
  std::map<int64_t, msg::TrackList> lists;  // the first list of each time
  auto tr = probe.reader<msg::TrackListPubSubType>("dsaa/tracks", "state_reliable",
                                                   [&](const msg::TrackList& l, const runtime::SampleMeta&) {
                                                     if (l.header().source() != kName) return;  // another test's on this domain
                                                     std::lock_guard<std::mutex> g(m);
                                                     lists.emplace(l.header().sample_time_ns(), l);
                                                   });
  auto nav_w = probe.writer<msg::NavStatePubSubType>("dsaa/nav/state", "sensor_fast");
  auto scan_w = probe.writer<msg::RadarScanPubSubType>("dsaa/radar/plots", "scan");
  auto svc = itest::start_service("fusion", fus, domain, dir, kName);
  ASSERT_TRUE(itest::wait_until([&] { return scan_w->matched_readers() > 0; }, 60s)) << itest::tail(dir + "/" + kName + ".log");

  std::size_t published = 0, matched_scans = 0, compared_tracks = 0, firm = 0;
  std::optional<int64_t> id_offset;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    msg::NavState n = runtime::nav_state_to_msg(steps[k].t_ns, steps[k].nav, msg::NAV_SOURCE_SIMULATOR);
    auto heard = [&] {
      std::lock_guard<std::mutex> g(m);
      return lists.count(steps[k].t_ns) > 0;
    };
    ASSERT_TRUE(itest::wait_until([&] {
      if (heard()) return true;
      nav_w->publish(n);
      std::this_thread::sleep_for(30ms);
      return heard();
    }, k == 0 ? 60s : 20s)) << "no track list at " << steps[k].t_ns << " ns\n" << itest::tail(dir + "/" + kName + ".log");
    msg::TrackList got;
    {
      std::lock_guard<std::mutex> g(m);
      got = lists.at(steps[k].t_ns);
    }
    bool ok = false;
    std::string why;
    for (std::size_t s = matched_scans; s <= published && !ok; ++s) {
      std::string w;
      const auto b = batch_tracks(cfg.tracker, steps, k, s);
      if (same(got, b, id_offset, w)) {
        ok = true;
        matched_scans = s;
        compared_tracks += b.size();
        for (const auto& r : b) firm += r.status == tracking::TrackStatus::Firm ? 1 : 0;
      } else if (s == published) {
        why = w;
      }
    }
    ASSERT_TRUE(ok) << "the service's tracks differ from the batch tracker's after " << matched_scans << " to " << published
                    << " scans: " << why;
    if (steps[k].scan) {  // after the navigation that covers it
      msg::RadarScan s = runtime::scan_to_msg(*steps[k].scan);
      ASSERT_TRUE(scan_w->publish(s));
      ++published;
    }
  }
  std::printf("fusion parity: %zu track lists equal, %zu track reports (%zu firm), %zu scans published, %zu seen in the lists\n",
              steps.size(), compared_tracks, firm, published, matched_scans);
  EXPECT_GE(published, 25u);
  EXPECT_GE(matched_scans + 3, published) << "the service should have taken nearly every scan by the end";
  EXPECT_GT(firm, 50u) << "the chase should give a firm track: the test compares tracks, not empty lists";
  EXPECT_TRUE(svc.running()) << itest::tail(dir + "/" + kName + ".log");
}
