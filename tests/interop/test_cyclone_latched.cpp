// Issue 12, the crash itself, in seconds: a latched writer (reliable, transient local, the
// "latched" profile) in this process, with the default participant profile, and two Eclipse
// Cyclone DDS readers in two processes joining one after the other, multicast-capable and with
// a participant index (itest::cyclone_loopback_uri). Under Fast DDS 2.9.1 the second reader's
// arrival made the writer select the readers' shared multicast locator, send the new reader its
// heartbeat on a unicast locator it never opened, and abort (OutputTrafficManager.hpp:87) — this
// test process with it. The profile's max_multicast_locators 0 keeps every reader on unicast.
// Each reader must then get the latched value it joined to and every sample after it, and a
// third reader killed with SIGKILL must leave the writer alive when its lease expires.
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>
#include <set>

#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"
#include "dsaa_msgs/Avoid.h"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "probe_support.hpp"

using namespace dsaa;
using namespace std::chrono_literals;

TEST(CycloneLatched, TwoForeignReadersOfALatchedTopicLeaveTheWriterAlive) {
  const std::string dir = itest::scratch_dir("cyclone_latched");
  const int domain = itest::unique_domain(43);
  runtime::Participant dds("latched_writer", domain, std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml");
  auto w = dds.writer<msg::ManeuverCommandPubSubType>("dsaa/avoid/command", "latched");
  // Keep last 1: a sample replaces the previous one, so each is published once every reader has
  // acknowledged the one before (and a new reader the latched value it joined to).
  auto acked = [&] {
    return w->raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  };
  auto publish = [&] {
    msg::ManeuverCommand c;
    c.mode(msg::AVOID_ADVISORY);
    w->publish(c);
    return acked();
  };
  ASSERT_TRUE(publish());  // seq 1: the latched value the first reader joins to

  itest::write_probe_spec(dir + "/reader.spec", {{"dsaa/avoid/command", "dsaa::msg::ManeuverCommand", true, true}});
  // A 2 s lease: a reader that leaves is dropped in seconds, whether it says goodbye or not.
  const std::vector<std::string> env = {"CYCLONEDDS_URI=" + itest::cyclone_loopback_uri(2)};
  auto a = runtime::ChildProcess::spawn(itest::probe_argv(domain, dir + "/reader.spec", dir + "/a.csv", "cyclone-a"), dir + "/a.log", env);
  ASSERT_TRUE(itest::wait_until([&] { return w->matched_readers() == 1; }, 20s)) << itest::tail(dir + "/a.log");
  ASSERT_TRUE(acked()) << "cyclone-a never acknowledged the latched value";
  ASSERT_TRUE(publish());  // seq 2: the latched value the second reader joins to
  auto b = runtime::ChildProcess::spawn(itest::probe_argv(domain, dir + "/reader.spec", dir + "/b.csv", "cyclone-b"), dir + "/b.log", env);
  // Under Fast DDS 2.9.1 this process aborted here, as the writer matched the second reader.
  ASSERT_TRUE(itest::wait_until([&] { return w->matched_readers() == 2; }, 20s)) << itest::tail(dir + "/b.log");
  ASSERT_TRUE(acked()) << "cyclone-b never acknowledged the latched value";
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(publish()) << "seq " << 3 + i << " not acknowledged by both readers";
  EXPECT_EQ(b.stop(10s), 0) << itest::tail(dir + "/b.log");
  ASSERT_TRUE(itest::wait_until([&] { return w->matched_readers() == 1; }, 20s)) << "cyclone-b left, but stays matched";
  // A foreign participant that vanishes without a goodbye (SIGKILL): its lease runs out.
  auto c = runtime::ChildProcess::spawn(itest::probe_argv(domain, dir + "/reader.spec", dir + "/c.csv", "cyclone-c"), dir + "/c.log", env);
  ASSERT_TRUE(itest::wait_until([&] { return w->matched_readers() == 2; }, 20s)) << itest::tail(dir + "/c.log");
  ASSERT_TRUE(acked());
  c.signal(SIGKILL);
  ASSERT_TRUE(itest::wait_until([&] { return w->matched_readers() == 1; }, 60s)) << "the killed reader was never dropped";
  ASSERT_TRUE(publish()) << "seq 6 not acknowledged";
  EXPECT_EQ(a.stop(10s), 0) << itest::tail(dir + "/a.log");

  auto seqs = [](const itest::ProbeOutput& o) {
    std::set<uint64_t> s;
    for (const auto& x : o.samples)
      if (x.source == "latched_writer") s.insert(x.seq);
    return s;
  };
  EXPECT_EQ(seqs(itest::read_probe_output(dir + "/a.csv")), (std::set<uint64_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(seqs(itest::read_probe_output(dir + "/b.csv")), (std::set<uint64_t>{2, 3, 4, 5}));
}
