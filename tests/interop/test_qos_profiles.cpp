// Every topic of the catalogue (docs/topics.md) with the deploy QoS profiles (deploy/qos):
// the system's writer profile matches both the consumers' reader profile of the same name and
// the recorder's, and the liveliness and deadline the profiles declare (docs/qos.md) are what
// the readers and writers really carry. A requested deadline or lease shorter than the
// offered one would make DDS refuse the match silently: this test is where that shows.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "dsaa/recorder/bus_types.hpp"
#include "dsaa/runtime/participant.hpp"
#include "dsaa/testing/harness.hpp"
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>

using namespace dsaa;
using namespace std::chrono_literals;

namespace {
const std::string kQos = std::string(DSAA_DEPLOY_DIR) + "/qos/dsaa_qos.xml";

struct Probe {
  std::string topic, writer_profile, reader_profile, recorder_profile;
  std::shared_ptr<void> writer, reader, recorder;
  std::function<void()> publish;
  std::atomic<int> got_reader{0}, got_recorder{0};
  double offered_deadline_s = 0, requested_deadline_s = 0, offered_lease_s = 0, requested_lease_s = 0, heartbeat_s = 0;
  bool reliable = false;
  eprosima::fastdds::dds::LivelinessQosPolicyKind offered_kind = eprosima::fastdds::dds::AUTOMATIC_LIVELINESS_QOS;
};

double seconds(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return -1;
  return d.seconds + d.nanosec * 1e-9;
}

template <typename PubSub>
void open(runtime::Participant& wp, runtime::Participant& rp, Probe& p) {
  using T = typename PubSub::type;
  auto w = wp.writer<PubSub>(p.topic, p.writer_profile);
  auto* probe = &p;
  auto r = rp.reader<PubSub>(p.topic, p.reader_profile, [probe](const T&, const runtime::SampleMeta&) { ++probe->got_reader; });
  auto rec = rp.reader<PubSub>(p.topic, p.recorder_profile, [probe](const T&, const runtime::SampleMeta&) { ++probe->got_recorder; });
  p.offered_deadline_s = seconds(w->raw()->get_qos().deadline().period);
  p.offered_lease_s = seconds(w->raw()->get_qos().liveliness().lease_duration);
  p.offered_kind = w->raw()->get_qos().liveliness().kind;
  p.reliable = w->raw()->get_qos().reliability().kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  p.heartbeat_s = seconds(w->raw()->get_qos().reliable_writer_qos().times.heartbeatPeriod);
  eprosima::fastdds::dds::DataReaderQos rq;
  auto* sub = rp.raw()->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(sub, nullptr);
  ASSERT_EQ(sub->get_datareader_qos_from_profile(p.reader_profile, rq), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) << p.reader_profile;
  rp.raw()->delete_subscriber(sub);
  p.requested_deadline_s = seconds(rq.deadline().period);
  p.requested_lease_s = seconds(rq.liveliness().lease_duration);
  auto sample = std::shared_ptr<T>(new T());  // images are ~1.2 MB: never on the stack
  p.publish = [w, sample] { w->raw()->write(sample.get()); };
  p.writer = w;
  p.reader = r;
  p.recorder = rec;
}
}  // namespace

TEST(QosProfiles, EveryCatalogueTopicMatchesItsConsumersAndTheRecorderWithLivelinessAndDeadline) {
  const int domain = itest::unique_domain(41);
  runtime::Participant wp("qos_writer", domain, kQos, "dsaa_participant", {}, runtime::security_from_env("harness"));
  runtime::Participant rp("qos_reader", domain, kQos, "dsaa_participant", {}, runtime::security_from_env("harness"));
  std::vector<std::unique_ptr<Probe>> probes;
  for (const auto& spec : bus::catalogue()) {
    auto p = std::make_unique<Probe>();
    p->topic = spec.default_name;
    p->writer_profile = spec.system_profile;
    p->reader_profile = spec.system_profile;  // consumers use the profile of the same name
    p->recorder_profile = spec.recorder_profile;
    ASSERT_TRUE(bus::with_type(spec.type_name, [&](auto tag) { open<typename decltype(tag)::type>(wp, rp, *p); })) << spec.type_name;
    probes.push_back(std::move(p));
  }
  // Best-effort topics lose what is sent before the match: publish until everything arrived.
  const bool all = itest::wait_until([&] {
    bool done = true;
    for (auto& p : probes) {
      if (p->got_reader == 0 || p->got_recorder == 0) {
        p->publish();
        done = false;
      }
    }
    return done;
  }, 20s);
  for (const auto& p : probes) {
    EXPECT_GT(p->got_reader.load(), 0) << p->topic << ": writer '" << p->writer_profile << "' does not reach reader '" << p->reader_profile << "'";
    EXPECT_GT(p->got_recorder.load(), 0) << p->topic << ": writer '" << p->writer_profile << "' does not reach the recorder's '" << p->recorder_profile << "'";
    // Every writer offers a 0.75 s MANUAL_BY_TOPIC liveliness lease; every consumer asks for it
    // but the command readers (any sender, other vendors' included) and the image readers (the
    // best-effort EO windows come only with answers; camera streams have their deadline).
    // The latched profile has none: a transient-local writer offering MANUAL_BY_TOPIC lost the
    // one camera info it wrote at start (Fast DDS 2.9.1, docs/qos.md).
    if (p->writer_profile == "latched") {
      EXPECT_EQ(p->offered_lease_s, -1) << p->topic;
      EXPECT_EQ(p->requested_lease_s, -1) << p->topic;
    } else {
      EXPECT_DOUBLE_EQ(p->offered_lease_s, 0.75) << p->topic;
      EXPECT_EQ(p->offered_kind, eprosima::fastdds::dds::MANUAL_BY_TOPIC_LIVELINESS_QOS) << p->topic;
    }
    if (p->reader_profile == "command" || p->reader_profile == "image") {
      EXPECT_EQ(p->requested_lease_s, -1) << p->topic;
    } else if (p->writer_profile != "latched") {  // checked above
      EXPECT_DOUBLE_EQ(p->requested_lease_s, 0.75) << p->topic;
    }
    // Periodic streams carry a deadline on both sides, events none.
    const std::string& prof = p->writer_profile;
    const double expected = prof == "sensor_fast" || prof == "truth" ? 0.2 : prof == "image" ? 0.3 : prof == "state_reliable" ? 0.5 : prof == "scan" ? 3.0 : -1;
    EXPECT_DOUBLE_EQ(p->offered_deadline_s, expected) << p->topic;
    EXPECT_DOUBLE_EQ(p->requested_deadline_s, expected) << p->topic;
    // A reliable writer repairs the last sample of a burst within 0.2 s (docs/qos.md, "Repair").
    if (p->reliable) {
      EXPECT_DOUBLE_EQ(p->heartbeat_s, 0.2) << p->topic;
    }
  }
  ASSERT_TRUE(all);
}
