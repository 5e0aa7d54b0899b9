// One DDS participant per service, QoS chosen by profile name from deploy/qos/dsaa_qos.xml.
// Writers stamp the common header (publish time, sequence number, source); readers hand each
// valid sample to a callback on the DDS listener thread. Both count messages for health.
#pragma once

#include <array>
#include <cstring>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <condition_variable>
#include <thread>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "dsaa/core/clock.hpp"
#include "dsaa/runtime/health.hpp"

namespace dsaa::runtime {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reception metadata handed to reader callbacks.
/// A DDS writer's identity (its instance handle: the writer's GUID), as a reader saw it.
using WriterId = std::array<uint8_t, 16>;

struct SampleMeta {
  int64_t source_timestamp_ns = 0;     // writer's DDS source timestamp
  int64_t reception_timestamp_ns = 0;  // wall clock when the sample was taken
  WriterId writer{};                   // the writer that sent it
};

/// A change of a reader's matched writers' liveliness (DDS LIVELINESS_CHANGED): `writer` is the
/// writer whose liveliness changed; `lost` when it stopped asserting liveliness within its lease
/// (a process killed, hung or cut off), else it became alive again or left cleanly.
struct LivelinessChange {
  WriterId writer{};
  int alive_change = 0;      // +1: a writer became alive; -1: one is no longer alive
  int not_alive_change = 0;  // +1: a writer lost its liveliness (lease expired)
  bool lost() const { return not_alive_change > 0; }
};

/// Short counter name for a topic: "dsaa/radar/plots" -> "radar.plots".
std::string topic_counter_name(const std::string& topic);

class Participant;

template <typename T>
class Writer {
 public:
  Writer(eprosima::fastdds::dds::DataWriter* w, std::string source, std::string topic, Counters* counters)
      : w_(w), source_(std::move(source)), topic_(std::move(topic)), counters_(counters),
        out_name_("out." + topic_counter_name(topic_)), err_name_("err.write." + topic_counter_name(topic_)) {}

  /// Stamps header.publish_time_ns, header.seq and header.source (sample_time_ns is the
  /// caller's), then writes. Returns false (and counts an error) when DDS refuses.
  bool publish(T& sample) {
    stamp(sample);
    const bool ok = w_->write(&sample);
    count(ok);
    return ok;
  }

  /// Zero-copy path for plain types: borrow a sample from the writer's pool, fill, publish.
  T* loan() {
    void* p = nullptr;
    if (w_->loan_sample(p) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) return nullptr;
    return static_cast<T*>(p);
  }
  bool publish_loaned(T* sample) {
    stamp(*sample);
    const bool ok = w_->write(sample);
    if (!ok) {
      void* p = sample;
      w_->discard_loan(p);
    }
    count(ok);
    return ok;
  }
  void discard(T* sample) {
    void* p = sample;
    w_->discard_loan(p);
  }

  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    w_->get_publication_matched_status(st);
    return st.current_count;
  }
  const std::string& topic() const { return topic_; }
  eprosima::fastdds::dds::DataWriter* raw() { return w_; }

 private:
  void stamp(T& s) {
    s.header().publish_time_ns(clock_.now_ns());
    s.header().seq(++seq_);
    if (s.header().source().size() == 0) s.header().source(source_);
  }
  void count(bool ok) {
    if (!counters_) return;
    counters_->add(ok ? out_name_ : err_name_);
  }
  eprosima::fastdds::dds::DataWriter* w_;
  std::string source_, topic_;
  Counters* counters_;
  std::string out_name_, err_name_;
  std::atomic<uint64_t> seq_{0};
  core::SystemClock clock_;
};

template <typename T>
class Reader : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&, const SampleMeta&)>;
  Reader(std::string topic, Callback cb, Counters* counters)
      : topic_(std::move(topic)), cb_(std::move(cb)), counters_(counters), sample_(std::make_unique<T>()),
        in_name_("in." + topic_counter_name(topic_)), lost_name_("lost." + topic_counter_name(topic_)),
        err_name_("err.callback." + topic_counter_name(topic_)),
        deadline_name_("deadline_missed." + topic_counter_name(topic_)),
        liveliness_lost_name_("liveliness_lost." + topic_counter_name(topic_)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    std::lock_guard<std::mutex> l(m_);
    while (reader->take_next_sample(sample_.get(), &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (counters_) counters_->add(in_name_);
      SampleMeta meta;
      meta.source_timestamp_ns = info.source_timestamp.to_ns();
      meta.reception_timestamp_ns = clock_.now_ns();
      std::memcpy(meta.writer.data(), static_cast<const uint8_t*>(info.publication_handle.value), meta.writer.size());
      try {
        cb_(*sample_, meta);
      } catch (const std::exception& e) {
        // A callback that throws must not take the listener thread down: count and go on.
        if (counters_) counters_->add(err_name_);
        if (on_error_) on_error_(topic_, e.what());
      }
    }
  }
  void on_sample_lost(eprosima::fastdds::dds::DataReader*, const eprosima::fastdds::dds::SampleLostStatus& s) override {
    if (counters_) counters_->add(lost_name_, static_cast<uint64_t>(s.total_count_change));
  }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) override {
    if (counters_) counters_->add(deadline_name_, static_cast<uint64_t>(s.total_count_change));
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
    if (counters_ && s.not_alive_count_change > 0)
      counters_->add(liveliness_lost_name_, static_cast<uint64_t>(s.not_alive_count_change));
    alive_ = s.alive_count;
    if (s.alive_count > 0) ever_alive_ = true;
    std::function<void(const LivelinessChange&)> f;
    {
      std::lock_guard<std::mutex> l(liveliness_m_);
      f = on_liveliness_;
    }
    if (!f) return;
    LivelinessChange c;
    std::memcpy(c.writer.data(), static_cast<const uint8_t*>(s.last_publication_handle.value), c.writer.size());
    c.alive_change = s.alive_count_change;
    c.not_alive_change = s.not_alive_count_change;
    f(c);
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    matched_ = s.current_count;
  }
  int matched_writers() const { return matched_.load(); }
  /// Writers on this topic whose liveliness holds (needs a reader profile with a lease:
  /// deploy/qos). A writer whose process was killed or hangs drops out within the lease
  /// (0.75 s), long before discovery forgets it (the participant lease, 6 s).
  int alive_writers() const { return alive_.load(); }
  /// True once a writer was alive here and none is now: the producer is gone (killed, hung,
  /// cut off, or stopped). Inputs watched this way are flagged within the liveliness lease.
  bool writers_lost() const { return ever_alive_.load() && (alive_.load() == 0 || matched_.load() == 0); }
  /// Blocks until no callback is running (used when the reader is torn down).
  void wait_idle() { std::lock_guard<std::mutex> l(m_); }
  void set_error_handler(std::function<void(const std::string&, const std::string&)> f) { on_error_ = std::move(f); }
  /// Called on the DDS thread for every liveliness change of a matched writer (QoS liveliness).
  void set_liveliness_handler(std::function<void(const LivelinessChange&)> f) {
    std::lock_guard<std::mutex> l(liveliness_m_);
    on_liveliness_ = std::move(f);
  }
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  Callback cb_;
  Counters* counters_;
  std::unique_ptr<T> sample_;  // images are ~1.2 MB: never on the stack
  std::string in_name_, lost_name_, err_name_, deadline_name_, liveliness_lost_name_;
  std::mutex liveliness_m_;
  std::function<void(const LivelinessChange&)> on_liveliness_;
  std::mutex m_;
  std::atomic<int> matched_{0};
  std::atomic<int> alive_{0};
  std::atomic<bool> ever_alive_{false};
  core::SystemClock clock_;
  std::function<void(const std::string&, const std::string&)> on_error_;
};

/// The participant profile of deploy/qos/dsaa_qos.xml a participant gets unless told otherwise.
inline constexpr const char* kDefaultParticipantProfile = "dsaa_participant";

/// DDS Security of one participant (docs/security.md): PKI-DH authentication with the
/// identity's certificate, access control by the signed governance and the identity's signed
/// permissions, AES-GCM-GMAC encryption. The material is made by scripts/dds_secrets.py from
/// deploy/security/permissions.yaml: <dir>/ca.pem, <dir>/governance.p7s,
/// <dir>/<identity>/{cert.pem,key.pem,permissions.p7s}.
struct DdsSecurity {
  bool enabled = false;
  std::string dir;       // absolute
  std::string identity;  // the certificate subject is CN=dsaa.<identity>
};

/// Security for `identity` as the environment sets it: on unless DSAA_DDS_SECURITY is off
/// (off|0|false, on|1|true; anything else is an error), in DSAA_DDS_SECURITY_DIR (default: the
/// source tree's deploy/secrets/dds). What test probes and tools use (identity "harness",
/// "operator").
DdsSecurity security_from_env(const std::string& identity);
/// Parses an on/off switch value ("DSAA_DDS_SECURITY"); throws std::invalid_argument naming `what`.
bool parse_switch(const std::string& value, const std::string& what);

/// What a participant knows of one remote participant of its domain: when it was discovered
/// (its SPDP announcement) and, secured, whether the DDS Security handshake with it completed.
struct PeerState {
  std::string guid;        // the remote participant's GUID prefix, hex
  std::string name;        // its participant name (the service's name)
  std::string subject;     // secured: the certificate subject of its identity token ("CN=dsaa.fusion"); "" without one
  double discovered_s = 0;  // monotonic time (s) it was discovered
  double authenticated_s = -1;  // monotonic time (s) the handshake completed; < 0: not (yet)
  bool refused = false;        // its handshake failed (the plugin found it UNAUTHORIZED)
  bool endpoints_seen = false;  // one of its readers or writers was discovered (so it authenticated us too)
  bool authenticated() const { return authenticated_s >= 0; }
};

/// How a secured participant joined its domain (Participant's join check, docs/security.md
/// "Start-up"): how long it took, how often the participant was made anew because a peer's
/// handshake never completed, and which peers those were.
struct JoinReport {
  double join_s = 0;       // from the first participant's creation to the end of the check
  int rejoins = 0;         // participants deleted and made anew
  int peers = 0;           // DSAA peers (an identity of this CA) it authenticated with
  bool complete = true;    // false: the check gave up (kJoinMaxRejoins, kJoinMaxS) with peers still stuck
  std::vector<std::string> stuck;  // per rejoin and at the end: "nav3 (CN=dsaa.navigation) 5.0 s unauthenticated"
};

/// What the join check (Participant) makes of its peers at `now` (monotonic s), the participant
/// having been created at `created_s`: done (every peer with an identity the plugin accepts is
/// authenticated, and at least Participant::kJoinMinS have passed), wait, or make the
/// participant anew because of `stuck` (peers unauthenticated Participant::kJoinStuckS after
/// their discovery, with no handshake completed for as long: a participant that is slow but
/// moving is left to finish). Peers without an identity (no DDS Security) or refused by the plugin
/// (another CA) are not waited for: they never authenticate, by design.
struct JoinDecision {
  enum Kind { Wait, Done, Rejoin } kind = Wait;
  int authenticated = 0;
  std::vector<PeerState> stuck;
};
JoinDecision join_decision(const std::vector<PeerState>& peers, double now, double created_s);
/// The peers (of `peers`) that announced an identity and have not authenticated within `after_s`
/// of their discovery, not refused by the plugin, and not superseded: a peer whose join check
/// made it anew leaves its old GUID behind, unauthenticated, until Fast DDS forgets it; when a
/// peer of the same name and subject discovered later has authenticated, the old one is that.
std::vector<PeerState> stuck_peers(const std::vector<PeerState>& peers, double now, double after_s);

class PeerWatch;

/// Owns the DomainParticipant, one Publisher, one Subscriber and the topics.
class Participant {
 public:
  /// Loads `qos_file` (Fast DDS XML profiles) and joins `domain_id` with `participant_profile`
  /// (empty: kDefaultParticipantProfile). `interfaces` (names like "eth1", or IPv4 addresses)
  /// become the whitelist of every UDPv4 transport of the profile. The participant never sends
  /// on an interface it does not list: a profile with Fast DDS's built-in transports, or with a
  /// UDP transport that has no whitelist once `interfaces` applied, is refused (DdsError).
  /// `security` enabled: the participant authenticates as its identity and is refused
  /// (DdsError naming the file) when a file of that identity is missing or rejected.
  Participant(const std::string& name, int domain_id, const std::string& qos_file,
              const std::string& participant_profile = "", const std::vector<std::string>& interfaces = {},
              const DdsSecurity& security = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A writer on `topic` with the data_writer profile `profile`. PubSubType is the
  /// fastddsgen-generated type support (e.g. dsaa::msg::NavStatePubSubType).
  template <typename PubSubType>
  std::shared_ptr<Writer<typename PubSubType::type>> writer(const std::string& topic, const std::string& profile,
                                                            Counters* counters = nullptr) {
    using T = typename PubSubType::type;
    auto* t = topic_for(topic, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    auto* w = publisher_->create_datawriter_with_profile(t, profile);
    if (!w) throw DdsError("cannot create writer on '" + topic + "' with QoS profile '" + profile + "' (" + refusal_hint("publish") + ")");
    add_live_writer(w);
    return std::shared_ptr<Writer<T>>(new Writer<T>(w, name_, topic, counters), [this](Writer<T>* p) {
      remove_live_writer(p->raw());
      publisher_->delete_datawriter(p->raw());
      delete p;
    });
  }

  /// The participant's own thread asserts the liveliness of every writer of this participant
  /// this often: the deploy profiles use MANUAL_BY_TOPIC liveliness (docs/qos.md: Fast DDS
  /// 2.9.1 lets any participant's AUTOMATIC assertion keep every remote writer of that kind
  /// alive, so a killed process's writers never lapsed).
  static constexpr double kLivelinessAssertPeriodS = 0.2;

  /// A reader on `topic` with the data_reader profile `profile`; `cb` runs on the DDS
  /// listener thread for every valid sample. The returned handle owns the DDS reader: when the
  /// last copy goes, the listener is detached, a callback in progress is waited for, and the
  /// reader is deleted — so a callback never runs on objects that have already gone.
  template <typename PubSubType>
  std::shared_ptr<Reader<typename PubSubType::type>> reader(
      const std::string& topic, const std::string& profile,
      typename Reader<typename PubSubType::type>::Callback cb, Counters* counters = nullptr) {
    using T = typename PubSubType::type;
    auto* t = topic_for(topic, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    auto* listener = new Reader<T>(topic, std::move(cb), counters);
    auto* r = subscriber_->create_datareader_with_profile(t, profile, listener);
    if (!r) {
      delete listener;
      throw DdsError("cannot create reader on '" + topic + "' with QoS profile '" + profile + "' (" + refusal_hint("subscribe") + ")");
    }
    return std::shared_ptr<Reader<T>>(listener, [this, r](Reader<T>* l) {
      r->set_listener(nullptr);
      l->wait_idle();
      subscriber_->delete_datareader(r);
      delete l;
    });
  }

  const std::string& name() const { return name_; }
  int domain_id() const { return domain_id_; }
  /// Where the participant's traffic goes, e.g. "SHM, UDPv4 on 127.0.0.1" (for the start-up log).
  const std::string& transports() const { return transports_; }
  /// "secured as dsaa.<identity>" or "unsecured" (for the start-up log).
  std::string security_summary() const;
  const DdsSecurity& security() const { return security_; }
  eprosima::fastdds::dds::DomainParticipant* raw() { return participant_; }

  /// The remote participants discovered and not (yet) gone, with their authentication state
  /// (docs/security.md, "Start-up").
  std::vector<PeerState> peers() const;
  /// Secured: stuck_peers of peers() (an identity, unauthenticated `after_s` after discovery, not
  /// refused, not superseded by a newer incarnation of the same service).
  std::vector<PeerState> unauthenticated_peers(double after_s) const;
  /// Called on a DDS thread at every discovery, authentication or removal of a remote participant.
  void set_peer_handler(std::function<void(const std::string& event, const PeerState&)> f);
  /// Secured: how the join check went (all zeros unsecured).
  const JoinReport& join_report() const { return join_; }

  /// The join check (secured only; docs/security.md, "Start-up"). Fast DDS 2.9.1 can leave a pair
  /// of participants that discovered each other unauthenticated for good (it never restarts the
  /// handshake with a participant it already knows), so before it creates any endpoint a new
  /// participant waits until every peer that announced an identity the plugin accepts is
  /// authenticated (join_decision). A peer still unauthenticated kJoinStuckS after its
  /// discovery, and no handshake completed for as long: the participant is deleted and made anew — a new GUID, so every peer starts a
  /// fresh handshake with it — at most kJoinMaxRejoins times and for at most kJoinMaxS in all;
  /// then it goes on (JoinReport::complete false) and the service reports the peers.
  static constexpr double kJoinMinS = 1.0;            // at least one SPDP announcement period (1 s)
  static constexpr double kJoinStuckS = 5.0;
  static constexpr int kJoinMaxRejoins = 4;
  static constexpr double kJoinMaxS = 40.0;

 private:
  eprosima::fastdds::dds::Topic* topic_for(const std::string& topic, eprosima::fastdds::dds::TypeSupport type);
  /// Why an endpoint may have been refused: an unknown profile, or (secured) a topic the
  /// identity's permissions do not grant.
  std::string refusal_hint(const std::string& action) const;

  std::string name_;
  int domain_id_;
  std::string transports_;
  DdsSecurity security_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::unique_ptr<PeerWatch> watch_;
  JoinReport join_;
  void create_domain_participant(const eprosima::fastdds::dds::DomainParticipantQos& qos);
  void join_check(const eprosima::fastdds::dds::DomainParticipantQos& qos);
  void add_live_writer(eprosima::fastdds::dds::DataWriter* w);
  void remove_live_writer(eprosima::fastdds::dds::DataWriter* w);
  void liveliness_loop();

  std::mutex m_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::mutex live_m_;
  std::condition_variable live_cv_;
  bool live_stop_ = false;
  std::vector<eprosima::fastdds::dds::DataWriter*> live_writers_;
  std::thread live_thread_;
};

}  // namespace dsaa::runtime
