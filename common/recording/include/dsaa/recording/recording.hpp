// A DSAA recording: one SQLite database (WAL mode) holding every sample seen on the bus.
//
//   topics(id, name, type_name, qos_profile)
//   samples(id, topic_id, source, seq, sample_time_ns, publish_time_ns, receive_time_ns, payload)
//   meta(key, value)                      -- schema version, creator, start time
//
// The payload is the sample's CDR serialization (the generated PubSubType::serialize output,
// encapsulation header included), so a reader deserializes it with the same type support.
// Writes are queued and inserted in batched transactions by a writer thread: a DDS callback
// only copies bytes into the queue and never waits for the disk.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

struct sqlite3;

namespace dsaa::recording {

/// Any failure to open, create, read or write a recording; the message names the file and why.
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr int kSchemaVersion = 1;

/// One recorded sample.
struct Sample {
  std::string topic;
  std::string type_name;
  std::string source;             // header.source of the writer
  uint64_t seq = 0;               // header.seq
  int64_t sample_time_ns = 0;     // header.sample_time_ns
  int64_t publish_time_ns = 0;    // header.publish_time_ns (writer's wall clock)
  int64_t receive_time_ns = 0;    // recorder's wall clock at reception
  std::vector<uint8_t> payload;   // CDR bytes
};

struct TopicInfo {
  std::string name;
  std::string type_name;
  std::string qos_profile;  // the profile the system's publishers use (replay writes with it)
  uint64_t count = 0;       // samples stored
};

/// What a Writer does when its path already holds a file: never overwrite it.
enum class Existing {
  Refuse,      // throw RecordingError naming the file
  NewSegment,  // write the first free "<stem>.<n><ext>" beside it (n = 1, 2, ...) instead
};

struct WriterOptions {
  Existing existing = Existing::Refuse;
  size_t batch_size = 500;          // samples per transaction at most
  double flush_period_s = 0.2;      // a partial batch is committed after this long
  size_t max_queue_bytes = 512u << 20;  // beyond this, samples are dropped (and counted)
};

/// Counters of a writer (thread-safe snapshot).
struct WriterStats {
  uint64_t queued = 0;     // accepted into the queue
  uint64_t written = 0;    // committed to the database
  uint64_t dropped = 0;    // refused: queue full, or after close()
  uint64_t queue_bytes = 0;
  uint64_t transactions = 0;
};

/// Creates (or truncates) a recording and writes it from a background thread.
class Writer {
 public:
  /// Creates `path` (parent folder must exist). A file already there (or its -wal) is never
  /// replaced: refused, or a new segment beside it (WriterOptions::existing; path() tells
  /// which). Throws RecordingError naming the path and the reason.
  explicit Writer(const std::string& path, WriterOptions opts = {});
  /// The file this writer records to.
  const std::string& path() const { return path_; }
  ~Writer();  // close()
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Declares a topic (idempotent; a second call with another type throws).
  void add_topic(const std::string& name, const std::string& type_name, const std::string& qos_profile);
  /// Queues a sample (topic must have been added). Never blocks on the disk; returns false if
  /// the sample was dropped (queue over max_queue_bytes, unknown topic, closed).
  bool write(Sample&& s);
  /// Blocks until everything queued so far is committed.
  void flush();
  /// Commits the rest, updates topic counts and closes the database. Idempotent.
  void close();
  WriterStats stats() const;
  /// The last background error ("" if none); a writer that failed drops what follows.
  std::string error() const;

 private:
  void run();
  void commit(std::deque<Sample>& batch);
  std::string path_;
  WriterOptions opts_;
  sqlite3* db_ = nullptr;
  mutable std::mutex m_;
  std::condition_variable cv_, done_cv_;
  std::deque<Sample> queue_;
  std::map<std::string, std::pair<int64_t, std::string>> topics_;  // name -> (id, type)
  WriterStats stats_;
  uint64_t in_flight_ = 0;
  bool closing_ = false, closed_ = false;
  std::string error_;
  std::thread thread_;
};

/// Which samples to read.
struct Query {
  std::set<std::string> topics;  // empty: all
  /// Order: by publish time (the writer's pace, for replay) or by receive time.
  enum class Order { Publish, Receive, Insertion } order = Order::Insertion;
};

/// Opens an existing recording read-only. Throws RecordingError for a missing file, a file that
/// is not SQLite, or one without the DSAA schema (or a newer schema version).
class Reader {
 public:
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  std::vector<TopicInfo> topics() const;
  std::optional<TopicInfo> topic(const std::string& name) const;
  /// Samples stored for a topic (0 when absent).
  uint64_t count(const std::string& topic) const;
  /// Calls `fn` for every matching sample in order; `fn` returns false to stop early.
  /// Returns the number of samples visited. A corrupt row throws RecordingError.
  uint64_t for_each(const Query& q, const std::function<bool(const Sample&)>& fn) const;
  std::string meta(const std::string& key) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

}  // namespace dsaa::recording
