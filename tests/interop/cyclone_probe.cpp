// dsaa-cyclone-probe — a foreign DDS participant on the DSAA bus: Eclipse Cyclone DDS (Debian's
// cyclonedds-dev, C API, types generated from idl/ by Cyclone's idlc at build time). It does what
// a ROS 2 tool on Cyclone or a ground tool would do: subscribe with Cyclone's defaults
// (multicast-capable) and count every sample; optionally publish a GcsCommand.
//
//   dsaa-cyclone-probe --domain N --spec FILE --out FILE [--name NAME]
//                      [--gcs-avoid-mode M --gcs-min-readers K]
//
// --spec: one reader per line, "<topic> <type> <reliable|best_effort> <volatile|transient_local>",
//   type as registered ("dsaa::msg::NavState"); '#' starts a comment.
// --out: written at exit (SIGTERM/SIGINT): one line per received sample
//   "<topic>,<source>,<seq>,<publish_time_ns>,<receive_ns>", after the lines
//   "#start_ns,<ns>" (all readers created), "#stop_ns,<ns>" and, per topic,
//   "#matched,<topic>,<first match ns or 0>,<most writers matched at once>".
// --gcs-avoid-mode: once the GcsCommand writer (reliable, volatile) matches K readers, publish
//   one GCS_SET_AVOID_MODE with int_param M on dsaa/gcs/commands (source and origin: NAME) and
//   wait for its acknowledgement.
// Exit code 0 on a clean stop, 2 with one line on a bad argument or a DDS error.
#include <dds/dds.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "Avoid.h"
#include "Camera.h"
#include "Eo.h"
#include "Gcs.h"
#include "Health.h"
#include "Navigation.h"
#include "Radar.h"
#include "Sim.h"
#include "Tracks.h"

namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct HeaderView {
  std::string source;
  uint64_t seq = 0;
  int64_t publish_time_ns = 0;
};

template <typename T>
HeaderView header_view(const void* sample) {
  const auto& h = static_cast<const T*>(sample)->header;
  return {std::string(h.source, strnlen(h.source, sizeof h.source)), h.seq, h.publish_time_ns};
}

struct TypeEntry {
  const dds_topic_descriptor_t* desc;
  HeaderView (*header)(const void*);
};

// Every top-level type of idl/ (each starts with its header).
const std::map<std::string, TypeEntry>& types() {
#define DSAA_CYCLONE_TYPE(T) {"dsaa::msg::" #T, {&dsaa_msg_##T##_desc, &header_view<dsaa_msg_##T>}}
  static const std::map<std::string, TypeEntry> t = {
      DSAA_CYCLONE_TYPE(SimTruth),      DSAA_CYCLONE_TYPE(SimControl),   DSAA_CYCLONE_TYPE(SimStatus),
      DSAA_CYCLONE_TYPE(NavState),      DSAA_CYCLONE_TYPE(RadarScan),    DSAA_CYCLONE_TYPE(EoRequest),
      DSAA_CYCLONE_TYPE(EoMeasurement), DSAA_CYCLONE_TYPE(EoWindow),     DSAA_CYCLONE_TYPE(TrackList),
      DSAA_CYCLONE_TYPE(ThreatList),    DSAA_CYCLONE_TYPE(ManeuverCommand), DSAA_CYCLONE_TYPE(GcsCommand),
      DSAA_CYCLONE_TYPE(Health),        DSAA_CYCLONE_TYPE(ImageVisible), DSAA_CYCLONE_TYPE(ImageThermal),
      DSAA_CYCLONE_TYPE(CameraInfo),    DSAA_CYCLONE_TYPE(CameraFrameTruth),
  };
#undef DSAA_CYCLONE_TYPE
  return t;
}

struct ReaderSpec {
  std::string topic, type;
  bool reliable = true, transient_local = false;
};

std::vector<ReaderSpec> load_spec(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read spec '" + path + "'");
  std::vector<ReaderSpec> out;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (auto c = line.find('#'); c != std::string::npos) line.resize(c);
    std::istringstream ls(line);
    ReaderSpec s;
    std::string rel, dur;
    if (!(ls >> s.topic)) continue;
    if (!(ls >> s.type >> rel >> dur)) throw std::invalid_argument(path + ":" + std::to_string(n) + ": needs <topic> <type> <reliability> <durability>");
    if (!types().count(s.type)) throw std::invalid_argument(path + ":" + std::to_string(n) + ": unknown type '" + s.type + "'");
    if (rel != "reliable" && rel != "best_effort") throw std::invalid_argument(path + ":" + std::to_string(n) + ": reliability must be reliable or best_effort");
    if (dur != "volatile" && dur != "transient_local") throw std::invalid_argument(path + ":" + std::to_string(n) + ": durability must be volatile or transient_local");
    s.reliable = rel == "reliable";
    s.transient_local = dur == "transient_local";
    out.push_back(s);
  }
  return out;
}

dds_entity_t check(dds_entity_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error(what + ": " + dds_strretcode(-e));
  return e;
}

struct Received {
  std::string topic, source;
  uint64_t seq;
  int64_t publish_time_ns, receive_ns;
};

struct ReaderState {
  ReaderSpec spec;
  const TypeEntry* type = nullptr;
  dds_entity_t reader = 0;
  int64_t first_match_ns = 0;
  uint32_t max_writers = 0;
};

/// Publishes one GCS_SET_AVOID_MODE once `min_readers` readers matched; true when done.
class GcsCommandOnce {
 public:
  GcsCommandOnce(dds_entity_t participant, const std::string& name, int mode, uint32_t min_readers)
      : name_(name), mode_(mode), min_readers_(min_readers) {
    const dds_entity_t topic = check(dds_create_topic(participant, &dsaa_msg_GcsCommand_desc, "dsaa/gcs/commands", nullptr, nullptr),
                                     "topic dsaa/gcs/commands");
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 50);
    writer_ = check(dds_create_writer(participant, topic, q, nullptr), "writer dsaa/gcs/commands");
    dds_delete_qos(q);
  }
  void poll() {
    if (sent_) return;
    dds_publication_matched_status_t st;
    if (dds_get_publication_matched_status(writer_, &st) != DDS_RETCODE_OK || st.current_count < min_readers_) return;
    dsaa_msg_GcsCommand c;
    std::memset(&c, 0, sizeof c);
    c.header.sample_time_ns = c.header.publish_time_ns = now_ns();
    c.header.seq = 1;
    std::snprintf(c.header.source, sizeof c.header.source, "%s", name_.c_str());
    c.command = dsaa_msg_GCS_SET_AVOID_MODE;
    c.command_id = 1;
    c.int_param = mode_;
    std::snprintf(c.origin, sizeof c.origin, "%s", name_.c_str());
    check(dds_write(writer_, &c), "write GcsCommand");
    const dds_return_t acked = dds_wait_for_acks(writer_, DDS_SECS(5));
    std::fprintf(stderr, "%s: GcsCommand avoid mode %d written to %u readers (%s)\n", name_.c_str(), mode_, st.current_count,
                 acked == DDS_RETCODE_OK ? "acknowledged" : "not acknowledged in 5 s");
    sent_ = true;
  }

 private:
  std::string name_;
  int mode_;
  uint32_t min_readers_;
  dds_entity_t writer_ = 0;
  bool sent_ = false;
};

int run(int argc, char** argv) {
  int domain = -1, gcs_mode = -1;
  uint32_t gcs_min_readers = 1;
  std::string spec_path, out_path, name = "cyclone-probe";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--domain") domain = std::stoi(val());
    else if (a == "--spec") spec_path = val();
    else if (a == "--out") out_path = val();
    else if (a == "--name") name = val();
    else if (a == "--gcs-avoid-mode") gcs_mode = std::stoi(val());
    else if (a == "--gcs-min-readers") gcs_min_readers = static_cast<uint32_t>(std::stoul(val()));
    else throw std::invalid_argument("unknown argument '" + a + "'");
  }
  if (domain < 0 || domain > 232) throw std::invalid_argument("--domain N (0..232) is required");
  if (spec_path.empty() || out_path.empty()) throw std::invalid_argument("--spec FILE and --out FILE are required");
  const auto specs = load_spec(spec_path);

  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  dds_qos_t* pq = dds_create_qos();
  dds_qset_entity_name(pq, name.c_str());
  const dds_entity_t participant = check(dds_create_participant(static_cast<dds_domainid_t>(domain), pq, nullptr), "participant");
  dds_delete_qos(pq);
  const dds_entity_t waitset = check(dds_create_waitset(participant), "waitset");

  std::vector<ReaderState> readers(specs.size());
  std::map<std::string, dds_entity_t> topics;
  for (size_t i = 0; i < specs.size(); ++i) {
    auto& r = readers[i];
    r.spec = specs[i];
    r.type = &types().at(r.spec.type);
    auto t = topics.find(r.spec.topic);
    if (t == topics.end())
      t = topics.emplace(r.spec.topic, check(dds_create_topic(participant, r.type->desc, r.spec.topic.c_str(), nullptr, nullptr),
                                             "topic " + r.spec.topic)).first;
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, r.spec.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
    dds_qset_durability(q, r.spec.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    // Deep history: the probe counts every sample; a reader's depth plays no part in matching.
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1000);
    r.reader = check(dds_create_reader(participant, t->second, q, nullptr), "reader " + r.spec.topic);
    dds_delete_qos(q);
    const dds_entity_t cond = check(dds_create_readcondition(r.reader, DDS_ANY_STATE), "read condition");
    check(dds_waitset_attach(waitset, cond, static_cast<dds_attach_t>(i)), "waitset attach");
  }
  std::unique_ptr<GcsCommandOnce> gcs;
  if (gcs_mode >= 0) gcs = std::make_unique<GcsCommandOnce>(participant, name, gcs_mode, gcs_min_readers);
  const int64_t start_ns = now_ns();
  std::fprintf(stderr, "%s: %zu readers on domain %d\n", name.c_str(), readers.size(), domain);

  std::vector<Received> got;
  got.reserve(1 << 16);
  std::vector<dds_attach_t> triggered(readers.size());
  constexpr int kBatch = 64;
  while (!g_stop) {
    const dds_return_t n = dds_waitset_wait(waitset, triggered.data(), triggered.size(), DDS_MSECS(100));
    if (n < 0) throw std::runtime_error(std::string("waitset: ") + dds_strretcode(-n));
    for (dds_return_t k = 0; k < n; ++k) {
      auto& r = readers[static_cast<size_t>(triggered[static_cast<size_t>(k)])];
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      dds_return_t taken;
      while ((taken = dds_take(r.reader, samples, infos, kBatch, kBatch)) > 0) {
        const int64_t t = now_ns();
        for (dds_return_t j = 0; j < taken; ++j) {
          if (!infos[j].valid_data) continue;
          const HeaderView h = r.type->header(samples[j]);
          got.push_back({r.spec.topic, h.source, h.seq, h.publish_time_ns, t});
        }
        dds_return_loan(r.reader, samples, taken);
      }
    }
    for (auto& r : readers) {
      dds_subscription_matched_status_t st;
      if (dds_get_subscription_matched_status(r.reader, &st) != DDS_RETCODE_OK) continue;
      if (st.current_count > 0 && r.first_match_ns == 0) r.first_match_ns = now_ns();
      if (st.current_count > r.max_writers) r.max_writers = st.current_count;
    }
    if (gcs) gcs->poll();
  }
  const int64_t stop_ns = now_ns();

  std::ofstream out(out_path);
  if (!out) throw std::runtime_error("cannot write '" + out_path + "'");
  out << "#start_ns," << start_ns << "\n#stop_ns," << stop_ns << "\n";
  for (const auto& r : readers) out << "#matched," << r.spec.topic << "," << r.first_match_ns << "," << r.max_writers << "\n";
  for (const auto& g : got) out << g.topic << "," << g.source << "," << g.seq << "," << g.publish_time_ns << "," << g.receive_ns << "\n";
  out.close();
  std::fprintf(stderr, "%s: %zu samples on %zu readers written to %s\n", name.c_str(), got.size(), readers.size(), out_path.c_str());
  dds_delete(participant);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "dsaa-cyclone-probe: error: " << e.what() << "\n";
    return 2;
  }
}
