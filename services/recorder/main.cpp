// recorder — subscribes to every topic of the catalogue (docs/topics.md) with the recorder QoS
// profiles and stores each sample, CDR-serialized, with its header times and its reception
// time, in one SQLite recording (common/recording). Images are decimated by config. The DDS
// callbacks only serialize and queue; a writer thread commits batches. README.md here.
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "dsaa/recorder/bus_types.hpp"
#include "dsaa/recording/recording.hpp"
#include "dsaa/runtime/service.hpp"

using namespace dsaa;

namespace {

/// Everything the recorder keeps per topic.
struct TopicState {
  bus::TopicSpec spec;
  std::string name;  // configured topic name
  std::string stored_counter, skipped_counter, dropped_counter;
  std::atomic<uint64_t> received{0};
  std::shared_ptr<void> reader;  // runtime::Reader<T>, type-erased
};

template <typename PubSubType>
void subscribe(runtime::Service& svc, recording::Writer& writer, TopicState& ts, uint64_t keep_every) {
  using T = typename PubSubType::type;
  auto type = std::make_shared<PubSubType>();
  writer.add_topic(ts.name, type->getName(), ts.spec.system_profile);
  auto* state = &ts;
  auto* w = &writer;
  auto* counters = &svc.counters();
  ts.reader = svc.reader<PubSubType>(ts.name, ts.spec.recorder_profile, [=](const T& sample, const runtime::SampleMeta& meta) {
    const uint64_t n = ++state->received;
    if (state->spec.image && (keep_every == 0 || (n - 1) % keep_every != 0)) {
      counters->add(state->skipped_counter);
      return;
    }
    const auto h = bus::header_fields(sample.header());
    recording::Sample s;
    s.topic = state->name;
    s.source = h.source;
    s.seq = h.seq;
    s.sample_time_ns = h.sample_time_ns;
    s.publish_time_ns = h.publish_time_ns;
    s.receive_time_ns = meta.reception_timestamp_ns;
    s.payload = bus::serialize(*type, sample);
    counters->add(w->write(std::move(s)) ? state->stored_counter : state->dropped_counter);
  });
}

}  // namespace

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "recorder", [](runtime::Service& svc) {
    const auto rc = svc.config().child("recorder");
    rc.check_keys({"path", "image_keep_every", "exclude", "batch_size", "flush_period_s", "max_queue_mb"});
    std::string path = rc.get<std::string>("path", "recording.db");
    if (const char* env = std::getenv("DSAA_RECORDING_PATH"); env && *env) path = env;
    const auto keep_every = rc.get<uint64_t>("image_keep_every", 10);
    std::set<std::string> exclude;
    if (rc.has("exclude"))
      for (const auto& k : rc.get<std::vector<std::string>>("exclude")) exclude.insert(k);
    recording::WriterOptions wo;
    wo.batch_size = static_cast<size_t>(rc.get_range("batch_size", 1, 100000, 500));
    wo.flush_period_s = rc.get_range("flush_period_s", 0.01, 10, 0.2);
    wo.max_queue_bytes = static_cast<size_t>(rc.get_range("max_queue_mb", 1, 16384, 512) * 1024 * 1024);

    const auto catalogue = bus::catalogue();
    std::set<std::string> known;
    for (const auto& s : catalogue) known.insert(s.key);
    for (const auto& k : exclude)
      if (!known.count(k)) throw std::invalid_argument(rc.file() + ": key 'recorder.exclude': unknown topic key '" + k + "'");

    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    // A file already at the path (an earlier run, this recorder before a restart) is never
    // replaced: the recording goes to the next segment beside it.
    wo.existing = recording::Existing::NewSegment;
    recording::Writer writer(path, wo);
    if (writer.path() != path) svc.log().warn("{} exists (never overwritten): recording to the new segment {}", path, writer.path());
    path = writer.path();
    svc.log().info("recording to {} (images: {})", path, keep_every == 0 ? std::string("none") : "1 in " + std::to_string(keep_every));

    std::vector<std::unique_ptr<TopicState>> topics;
    for (const auto& spec : catalogue) {
      const std::string name = svc.topic(spec.key, spec.default_name);  // an excluded topic's key stays valid
      if (exclude.count(spec.key)) continue;
      auto ts = std::make_unique<TopicState>();
      ts->spec = spec;
      ts->name = name;
      const auto c = runtime::topic_counter_name(ts->name);
      ts->stored_counter = "rec." + c;
      ts->skipped_counter = "skip." + c;
      ts->dropped_counter = "drop." + c;
      const bool ok = bus::with_type(spec.type_name, [&](auto tag) {
        subscribe<typename decltype(tag)::type>(svc, writer, *ts, keep_every);
      });
      if (!ok) throw std::logic_error("catalogue type " + spec.type_name + " missing from the registry");
      topics.push_back(std::move(ts));
    }
    svc.set_state(runtime::State::Running, "recording " + std::to_string(topics.size()) + " topics to " + path);
    svc.run_at(1.0, [&] {
      const auto st = writer.stats();
      svc.counters().set("queue_bytes", st.queue_bytes);
      svc.counters().set("written", st.written);
      if (!writer.error().empty() && svc.state() != runtime::State::Error) {
        svc.log().error("recording failed: {}", writer.error());
        svc.set_state(runtime::State::Error, writer.error().substr(0, 120));
      }
    });
    writer.close();
    const auto st = writer.stats();
    svc.log().info("recording closed: {} samples written, {} dropped, {} transactions", st.written, st.dropped, st.transactions);
    if (!writer.error().empty()) throw std::runtime_error(writer.error());
    svc.outputs_complete();  // the readers' deletion below is DDS teardown only
  });
}
