// Multi-process: scene_projector (GigE Vision devices on loopback) -> camera service (Aravis
// capture) -> DDS -> this test. Checks that the image received over DDS is bit-exact the
// renderer's output for the same truth and frame index, that killing the projector is reported
// in the camera's health and recovered from, that 10 % packet loss on the device's stream (an
// iptables rule, as root) is reported within a second and recovered from, and that impossible
// configurations fail at startup.
// Needs loopback addresses 127.0.0.21-23 on lo (added here when running as root).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "dsaa/camera/camera_settings.hpp"
#include "dsaa/gige/device_server.hpp"
#include "dsaa/render/renderer.hpp"
#include "dsaa/render/truth_scene.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/runtime/process.hpp"
#include "dsaa/runtime/truth_convert.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/CameraPubSubTypes.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/SimPubSubTypes.h"
#include "projection.hpp"

using namespace dsaa;
using namespace std::chrono_literals;

namespace {

const std::string kBin = DSAA_BIN_DIR;
const std::string kQos = std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml";
int domain() { return 150 + static_cast<int>(getpid() % 80); }

std::string temp_dir() {
  static std::string d = [] {
    char t[] = "/tmp/dsaa_camera_pipeline_XXXXXX";
    return std::string(mkdtemp(t));
  }();
  return d;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = temp_dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string camera_yaml(const std::string& id, const std::string& modality, const std::string& address,
                        const std::string& format, double rate, const std::string& model) {
  std::ostringstream s;
  s << "service: {name: camera." << id << "}\n"
    << "dds: {domain_id: " << domain() << ", qos_file: " << kQos << "}\n"
    << "health: {period_s: 0.25}\n"
    << "camera:\n  id: " << id << "\n  modality: " << modality << "\n  device: " << address
    << "\n  pixel_format: " << format << "\n  frame_rate_hz: " << rate << "\n  exposure_s: 0.005\n"
    << "  link_timeout_s: 1.0\n  reconnect_initial_s: 0.2\n  reconnect_max_s: 1.0\n"
    << "  startup_timeout_s: 10\n  model: " << model << "\n";
  return s.str();
}

const char* kPanModel =
    "{width_px: 1280, height_px: 960, fx_px: 1434.115, fy_px: 1436.389, cx_px: 643.563, "
    "cy_px: 473.611, k1: -0.240, k2: 0.201, p1: 0.001, p2: 0.002}";
const char* kIrModel = "{width_px: 320, height_px: 240, fx_px: 752.741, fy_px: 757.650, cx_px: 159.5, cy_px: 119.5}";
const char* kEnvironment = "{seed: 7, cloud_cover: 0.3}";

std::string projector_yaml(const std::vector<std::string>& camera_files) {
  std::ostringstream s;
  s << "service: {name: scene_projector}\n"
    << "dds: {domain_id: " << domain() << ", qos_file: " << kQos << "}\n"
    << "health: {period_s: 0.25}\n"
    << "projector:\n  environment: " << kEnvironment << "\n  cameras:\n";
  for (const auto& f : camera_files) s << "    - {camera_config: " << f << "}\n";
  return s.str();
}

bool ensure_address(const std::string& a) {
  if (gige::address_on_interface(a)) return true;
  if (geteuid() != 0) return false;
  const std::string cmd = "ip addr add " + a + "/8 dev lo 2>/dev/null";
  return std::system(cmd.c_str()) == 0 && gige::address_on_interface(a);
}

using itest::wait_until;  // bounded polling (tests/support)

msg::SimTruth test_truth() {
  msg::SimTruth t;
  t.header().sample_time_ns(1);
  t.sim_time_s(12.5);
  t.ownship().alt_m(1000.0);
  t.ownship().position_ned_m().z(-1000.0);
  t.ownship().heading_rad(0.2);
  t.ownship().pitch_rad(0.02);
  t.ownship().roll_rad(-0.05);
  msg::AircraftState a;
  a.id(3);
  a.aircraft_type(msg::AIRCRAFT_VLA);
  // 1.5 km ahead along the heading, 40 m above: well inside the pan camera's view.
  a.position_ned_m().x(1500.0 * std::cos(0.2));
  a.position_ned_m().y(1500.0 * std::sin(0.2));
  a.position_ned_m().z(-1040.0);
  a.velocity_ned_mps().x(-45.0);
  a.alt_m(1040.0);
  t.intruders().push_back(a);
  t.sun_azimuth_rad(3.0);
  t.sun_elevation_rad(0.5);
  return t;
}

class Pipeline : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* a : {"127.0.0.21", "127.0.0.22", "127.0.0.23"})
      if (!ensure_address(a))
        GTEST_SKIP() << "loopback address " << a << " missing and not root: run "
                     << "services/scene_projector/setup_loopback.sh 21 3";
    pan_cfg_ = write("camera_pan.yaml", camera_yaml("pan", "panchromatic", "127.0.0.21", "Mono8", 10, kPanModel));
    ir_cfg_ = write("camera_ir.yaml", camera_yaml("ir_left", "thermal", "127.0.0.22", "Mono16", 30, kIrModel));
    proj_cfg_ = write("projector.yaml", projector_yaml({pan_cfg_, ir_cfg_}));
  }
  runtime::ChildProcess start_projector() {
    return runtime::ChildProcess::spawn({kBin + "/scene_projector", "--config", proj_cfg_},
                                        temp_dir() + "/projector.log");
  }
  runtime::ChildProcess start_camera(const std::string& cfg, const std::string& log) {
    return runtime::ChildProcess::spawn({kBin + "/camera", "--config", cfg}, temp_dir() + "/" + log);
  }
  std::string pan_cfg_, ir_cfg_, proj_cfg_;
};

}  // namespace

TEST_F(Pipeline, FrameOverDdsEqualsRendererOutput) {
  runtime::Participant dds("pipeline_test", domain(), kQos, "", {}, runtime::security_from_env("harness"));
  const msg::SimTruth truth = test_truth();
  auto truth_writer = dds.writer<msg::SimTruthPubSubType>("dsaa/sim/truth", "truth");

  std::mutex m;
  std::map<uint32_t, std::vector<uint8_t>> pan_images, ir_images;
  std::map<uint32_t, int64_t> image_stamps;  // frame id -> device timestamp (pan and IR ids may collide: compared per match)
  std::map<uint32_t, msg::CameraFrameTruth> pan_truth, ir_truth;
  auto keep_image = [&](auto& store, const auto& img) {
    std::lock_guard<std::mutex> l(m);
    const std::size_t n = static_cast<std::size_t>(img.step()) * img.height();
    store[img.frame_id()] = std::vector<uint8_t>(img.data().begin(), img.data().begin() + n);
    if (&store == &pan_images) image_stamps[img.frame_id()] = img.device_timestamp_ns();
    if (store.size() > 8) store.erase(store.begin());
  };
  auto r1 = dds.reader<msg::ImageVisiblePubSubType>("dsaa/camera/pan/image", "image",
      [&](const msg::ImageVisible& i, const runtime::SampleMeta&) {
        EXPECT_EQ(i.width(), 1280);
        EXPECT_EQ(i.height(), 960);
        EXPECT_EQ(i.pixel_format(), static_cast<uint32_t>(msg::PIXEL_MONO8));
        keep_image(pan_images, i);
      });
  auto r2 = dds.reader<msg::ImageThermalPubSubType>("dsaa/camera/ir_left/image", "image",
      [&](const msg::ImageThermal& i, const runtime::SampleMeta&) {
        EXPECT_EQ(i.pixel_format(), static_cast<uint32_t>(msg::PIXEL_MONO16));
        keep_image(ir_images, i);
      });
  auto keep_truth = [&](auto& store, const msg::CameraFrameTruth& t) {
    std::lock_guard<std::mutex> l(m);
    if (t.sim_time_s() == truth.sim_time_s()) store[t.frame_id()] = t;
  };
  auto r3 = dds.reader<msg::CameraFrameTruthPubSubType>("dsaa/sim/camera/pan/truth", "event_reliable",
      [&](const msg::CameraFrameTruth& t, const runtime::SampleMeta&) { keep_truth(pan_truth, t); });
  auto r4 = dds.reader<msg::CameraFrameTruthPubSubType>("dsaa/sim/camera/ir_left/truth", "event_reliable",
      [&](const msg::CameraFrameTruth& t, const runtime::SampleMeta&) { keep_truth(ir_truth, t); });

  auto projector = start_projector();
  auto pan = start_camera(pan_cfg_, "pan.log");
  auto ir = start_camera(ir_cfg_, "ir.log");

  // Find a frame id present both as an image and as truth of our scene.
  auto match = [&](auto& images, auto& truths) -> std::optional<std::pair<std::vector<uint8_t>, msg::CameraFrameTruth>> {
    std::lock_guard<std::mutex> l(m);
    for (const auto& [id, img] : images) {
      auto t = truths.find(id);
      if (t != truths.end()) return std::make_pair(img, t->second);
    }
    return std::nullopt;
  };
  std::optional<std::pair<std::vector<uint8_t>, msg::CameraFrameTruth>> pan_match, ir_match;
  ASSERT_TRUE(wait_until([&] {
    msg::SimTruth t = truth;
    truth_writer->publish(t);
    if (!pan_match) pan_match = match(pan_images, pan_truth);
    if (!ir_match) ir_match = match(ir_images, ir_truth);
    return pan_match && ir_match;
  }, 40s)) << "pan images " << pan_images.size() << " truths " << pan_truth.size() << "; ir images "
           << ir_images.size() << " truths " << ir_truth.size() << " (logs in " << temp_dir() << ")";

  // Render the same frames here, from the same configuration, truth and frame index.
  const auto env = render::environment_from_config(config::Config::from_string(kEnvironment));
  const auto scene = render::scene_from_truth(runtime::truth_from_msg(truth), env);
  for (auto* mt : {&*pan_match, &*ir_match}) {
    const bool is_pan = mt == &*pan_match;
    const auto settings = camera::load_camera_settings(
        config::Config::load_file(is_pan ? pan_cfg_ : ir_cfg_).child("camera"));
    render::SensorModel sensor;
    sensor.modality = is_pan ? render::Modality::kPanchromatic : render::Modality::kThermal;
    render::Renderer renderer(settings.model, sensor);
    const auto expect = renderer.render_window(scene, mt->second.render_index(),
                                               cv::Rect(0, 0, settings.model.width(), settings.model.height()));
    std::vector<uint8_t> bytes(mt->first.size());
    ASSERT_TRUE(projector::copy_image(expect.image, bytes.data(), bytes.size()));
    std::size_t differing = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i) differing += bytes[i] != mt->first[i];
    EXPECT_EQ(differing, 0u) << settings.id << " frame " << mt->second.frame_id();
    // The intruder is in the pan camera's view and its truth says so. The frame is stamped with
    // the time of the scene it shows (projector device_clock: scenario): exactly the truth's
    // stamp, however long after it the frame was rendered and served.
    if (is_pan) {
      std::lock_guard<std::mutex> l(m);
      ASSERT_TRUE(image_stamps.count(mt->second.frame_id()));
      EXPECT_EQ(image_stamps[mt->second.frame_id()], mt->second.device_timestamp_ns());
      EXPECT_EQ(mt->second.device_timestamp_ns(), truth.header().sample_time_ns());
      ASSERT_EQ(mt->second.intruders().size(), 1u);
      EXPECT_TRUE(mt->second.intruders()[0].in_fov());
      EXPECT_NEAR(mt->second.intruders()[0].range_m(), std::hypot(1500.0, 40.0), 1.0);
    }
  }

  // Every served frame is a render of its own (the projector renders the next frame when the
  // device has taken the last one): consecutive frame ids carry different render indices. The
  // device serves a render again only when the next one is more than 3/4 of a period late,
  // which a loaded 2-core box can make happen; at most 1 pair in 5 may (the render thread on its
  // own clock repeated a third of the frames at load 20, docs/renderer.md).
  auto consecutive = [](const std::map<uint32_t, msg::CameraFrameTruth>& t, std::size_t& repeats) {
    std::size_t pairs = 0;
    repeats = 0;
    for (auto it = t.begin(); it != t.end() && std::next(it) != t.end(); ++it) {
      const auto next = std::next(it);
      if (next->first != it->first + 1) continue;
      ++pairs;
      repeats += next->second.render_index() == it->second.render_index();
    }
    return pairs;
  };
  std::size_t pan_repeats = 0, ir_repeats = 0;
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard<std::mutex> l(m);
    return consecutive(pan_truth, pan_repeats) >= 10 && consecutive(ir_truth, ir_repeats) >= 30;
  }, 30s)) << "pan truths " << pan_truth.size() << ", ir truths " << ir_truth.size();
  std::lock_guard<std::mutex> l(m);
  const std::size_t pan_pairs = consecutive(pan_truth, pan_repeats), ir_pairs = consecutive(ir_truth, ir_repeats);
  EXPECT_LE(5 * pan_repeats, pan_pairs) << pan_repeats << " of " << pan_pairs << " pan frames repeat the frame before";
  EXPECT_LE(5 * ir_repeats, ir_pairs) << ir_repeats << " of " << ir_pairs << " IR frames repeat the frame before";
}

namespace {
uint64_t counter(const msg::Health& h, const std::string& name) {
  for (const auto& c : h.counters())
    if (std::string(c.name()) == name) return c.value();
  return UINT64_MAX;
}

}  // namespace

TEST_F(Pipeline, ProjectorLossIsReportedAndRecovered) {
  runtime::Participant dds("pipeline_health", domain(), kQos, "", {}, runtime::security_from_env("harness"));
  itest::HealthWatch board(dds);
  auto state_is = [&](msg::ServiceState s, uint64_t link_up) {
    const auto h = board.latest("camera.ir_left");
    return h && h->state() == s && counter(*h, "link_up") == link_up;
  };
  auto frames = [&] {
    const auto h = board.latest("camera.ir_left");
    return h ? counter(*h, "frames") : 0;
  };
  auto projector = start_projector();
  auto ir = start_camera(ir_cfg_, "ir_loss.log");
  ASSERT_TRUE(wait_until([&] { return state_is(msg::SERVICE_RUNNING, 1) && frames() > 10 && frames() != UINT64_MAX; }, 30s))
      << "camera never streamed (logs in " << temp_dir() << ")";

  projector.signal(SIGKILL);  // the device vanishes without a goodbye
  projector.wait_for(5000ms);
  ASSERT_TRUE(wait_until([&] { return state_is(msg::SERVICE_DEGRADED, 0); }, 15s));
  {
    const msg::Health h = *board.latest("camera.ir_left");
    EXPECT_NE(std::string(h.message()).find("lost"), std::string::npos) << h.message();
    EXPECT_GE(counter(h, "link_losses"), 1u);
  }
  EXPECT_TRUE(ir.running());

  const uint64_t before = frames();
  projector = start_projector();
  ASSERT_TRUE(wait_until([&] { return state_is(msg::SERVICE_RUNNING, 1) && frames() > before + 10; }, 30s))
      << "camera did not recover (logs in " << temp_dir() << ")";
  EXPECT_GE(counter(*board.latest("camera.ir_left"), "connects"), 2u);
}

namespace {
/// A kernel firewall rule dropping a random fraction of the UDP packets that a device address
/// sends: its GVSP stream; GVCP control (port 3956) is spared, so the device stays reachable and
/// only its frames break, as on a lossy GigE link. On the sender's side (OUTPUT): running as
/// root, Aravis receives GVSP through a packet socket, which sees packets before INPUT would
/// drop them. Removed by remove() or the destructor.
class PacketDrop {
 public:
  PacketDrop(const std::string& source, double fraction) {
    std::ostringstream s;
    s << "-s " << source << " -p udp ! --sport 3956 -m statistic --mode random --probability " << fraction
      << " -m comment --comment dsaa_camera_test_" << getpid() << " -j DROP";
    spec_ = s.str();
    installed_ = std::system(("iptables -w 5 -I OUTPUT " + spec_ + " 2>/dev/null").c_str()) == 0;
  }
  ~PacketDrop() { remove(); }
  bool installed() const { return installed_; }
  void remove() {
    if (installed_) installed_ = std::system(("iptables -w 5 -D OUTPUT " + spec_).c_str()) != 0;
  }

 private:
  std::string spec_;
  bool installed_ = false;
};
}  // namespace

// Issue 14, fault injection: 10 % of the thermal camera's GVSP packets dropped by the kernel
// (every 150 kB frame then misses packets: the fake device answers no resend). The camera must
// say so within a second (DEGRADED, "no complete frame", link still up), and stream complete
// frames again within two seconds of the loss ending. The measured times are printed as a row of
// docs/reliability.md's fault table.
TEST_F(Pipeline, PacketLossIsReportedAndRecovered) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root for an iptables rule";
  runtime::Participant dds("pipeline_loss", domain(), kQos, "", {}, runtime::security_from_env("harness"));
  itest::HealthWatch board(dds);
  auto ir_health = [&] { return board.latest("camera.ir_left"); };
  auto projector = start_projector();
  auto ir = start_camera(ir_cfg_, "ir_packet_loss.log");
  ASSERT_TRUE(wait_until([&] {
    const auto h = ir_health();
    return h && h->state() == msg::SERVICE_RUNNING && counter(*h, "frames") != UINT64_MAX && counter(*h, "frames") > 10;
  }, 30s)) << "camera never streamed (logs in " << temp_dir() << ")";

  const auto t_loss = std::chrono::steady_clock::now();
  PacketDrop drop("127.0.0.22", 0.10);
  if (!drop.installed()) GTEST_SKIP() << "iptables with the statistic match is not available here";
  ASSERT_TRUE(wait_until([&] {
    const auto h = ir_health();
    return h && h->state() == msg::SERVICE_DEGRADED && std::string(h->message()).find("no complete frame") != std::string::npos;
  }, 10s)) << "10 % packet loss never reported: " << [&] {
    const auto h = ir_health();
    std::ostringstream o;
    if (h) o << "state " << h->state() << " '" << h->message() << "' frames " << counter(*h, "frames") << " incomplete "
             << counter(*h, "drops.incomplete") << " missed " << counter(*h, "drops.missed");
    return o.str();
  }() << " (logs in " << temp_dir() << ")";
  const double detected_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_loss).count();
  const auto lossy = *ir_health();
  EXPECT_EQ(counter(lossy, "link_up"), 1u) << "the device is reachable: only its frames break";
  EXPECT_GT(counter(lossy, "drops.incomplete"), 0u);
  EXPECT_TRUE(ir.running());

  const uint64_t frames_at_end = counter(lossy, "frames");
  const auto t_end = std::chrono::steady_clock::now();
  drop.remove();
  ASSERT_FALSE(drop.installed()) << "could not remove the iptables rule";
  ASSERT_TRUE(wait_until([&] {
    const auto h = ir_health();
    return h && h->state() == msg::SERVICE_RUNNING && counter(*h, "frames") > frames_at_end + 5;
  }, 10s)) << "camera did not recover after the loss ended (logs in " << temp_dir() << ")";
  const double recovered_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_end).count();
  std::printf("| camera packet loss 10 %% (iptables, GVSP of camera.ir_left) | camera health: DEGRADED \"no complete frame\" | %.2f | - | %.2f | frames while lossy: incomplete, counted |\n",
              detected_s, recovered_s);
  // Goals 1 s and 2 s; the bounds leave room for a loaded CI machine.
  EXPECT_LT(detected_s, 2.5);
  EXPECT_LT(recovered_s, 3.0);
}

TEST_F(Pipeline, ImpossibleConfigurationsFailAtStartup) {
  // Statically impossible: a panchromatic camera asking for thermal pixels.
  const std::string bad_format = write("bad_format.yaml",
      camera_yaml("pan", "panchromatic", "127.0.0.21", "Mono16", 10, kPanModel));
  auto c1 = start_camera(bad_format, "bad_format.log");
  const auto rc1 = c1.wait_for(20000ms);
  ASSERT_TRUE(rc1.has_value());
  EXPECT_NE(*rc1, 0);

  // Impossible on the device: the camera wants 320x240, the device's sensor is 160x120.
  const std::string small_dev = write("small_dev.yaml",
      camera_yaml("ir_right", "thermal", "127.0.0.23", "Mono16", 30,
                  "{width_px: 160, height_px: 120, fx_px: 376.37, fy_px: 378.83, cx_px: 79.5, cy_px: 59.5}"));
  const std::string proj = write("small_projector.yaml", projector_yaml({small_dev}));
  auto projector = runtime::ChildProcess::spawn({kBin + "/scene_projector", "--config", proj},
                                                temp_dir() + "/small_projector.log");
  const std::string wants_more = write("wants_more.yaml",
      camera_yaml("ir_right", "thermal", "127.0.0.23", "Mono16", 30, kIrModel));
  auto c2 = start_camera(wants_more, "wants_more.log");
  const auto rc2 = c2.wait_for(30000ms);
  ASSERT_TRUE(rc2.has_value()) << "camera kept running against a too-small sensor";
  EXPECT_NE(*rc2, 0);

  std::ifstream f1(temp_dir() + "/bad_format.log"), f2(temp_dir() + "/wants_more.log");
  std::stringstream l1, l2;
  l1 << f1.rdbuf();
  l2 << f2.rdbuf();
  EXPECT_NE(l1.str().find("camera.pixel_format': 'Mono16' does not suit a panchromatic camera"), std::string::npos) << l1.str();
  EXPECT_NE(l2.str().find("does not fit the sensor 160x120"), std::string::npos) << l2.str();
}
