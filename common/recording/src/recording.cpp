#include <filesystem>
#include "dsaa/recording/recording.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <sys/stat.h>

namespace dsaa::recording {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, sqlite3* db = nullptr) {
  std::string msg = path + ": " + what;
  if (db) msg += ": " + std::string(sqlite3_errmsg(db));
  throw RecordingError(msg);
}

void exec(sqlite3* db, const std::string& path, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string e = err ? err : "unknown error";
    sqlite3_free(err);
    fail(path, std::string("cannot execute '") + sql + "': " + e);
  }
}

/// RAII prepared statement.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& path, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK) fail(path, "cannot prepare '" + sql + "'", db);
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  sqlite3_stmt* get() { return s_; }
  std::string text(int col) {
    const auto* t = sqlite3_column_text(s_, col);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

const char* kSchema =
    "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
    "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, type_name TEXT NOT NULL,"
    " qos_profile TEXT NOT NULL);"
    "CREATE TABLE samples(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL REFERENCES topics(id),"
    " source TEXT NOT NULL, seq INTEGER NOT NULL, sample_time_ns INTEGER NOT NULL,"
    " publish_time_ns INTEGER NOT NULL, receive_time_ns INTEGER NOT NULL, payload BLOB NOT NULL);"
    "CREATE INDEX samples_topic ON samples(topic_id);";

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

// ---------------------------------------------------------------------------------- Writer

namespace {
bool taken(const std::string& p) {
  std::error_code ec;
  return std::filesystem::exists(p, ec) || std::filesystem::exists(p + "-wal", ec) || ec;
}
// The path to record to: `path` when free, else per `existing`.
std::string free_path(const std::string& path, Existing existing) {
  if (!taken(path)) return path;
  if (existing == Existing::Refuse)
    throw RecordingError(path + ": a file is already there; a recording is never overwritten (move it, or choose another path)");
  const std::filesystem::path p(path);
  for (int n = 1; n < 10000; ++n) {
    const std::string c = (p.parent_path() / (p.stem().string() + "." + std::to_string(n) + p.extension().string())).string();
    if (!taken(c)) return c;
  }
  throw RecordingError(path + ": no free segment name beside it (" + p.stem().string() + ".1 .. .9999 taken)");
}
}  // namespace

Writer::Writer(const std::string& path, WriterOptions opts) : opts_(opts) {
  if (opts_.batch_size == 0) fail(path, "batch_size must be at least 1");
  if (!(opts_.flush_period_s > 0)) fail(path, "flush_period_s must be positive");
  path_ = free_path(path, opts_.existing);
  const std::string& target = path_;
  if (sqlite3_open_v2(target.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    std::string e = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(target + ": cannot create recording: " + e);
  }
  try {
    exec(db_, target, "PRAGMA journal_mode=WAL;");
    exec(db_, target, "PRAGMA synchronous=NORMAL;");
    exec(db_, target, kSchema);
    Stmt m(db_, target, "INSERT INTO meta(key, value) VALUES (?, ?)");
    const std::pair<std::string, std::string> rows[] = {{"schema_version", std::to_string(kSchemaVersion)},
                                                        {"creator", "dsaa_recording"},
                                                        {"created_ns", std::to_string(wall_ns())}};
    for (const auto& [k, v] : rows) {
      sqlite3_bind_text(m.get(), 1, k.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(m.get(), 2, v.c_str(), -1, SQLITE_TRANSIENT);
      if (sqlite3_step(m.get()) != SQLITE_DONE) fail(target, "cannot write meta", db_);
      sqlite3_reset(m.get());
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
  thread_ = std::thread([this] { run(); });
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {
  }
}

void Writer::add_topic(const std::string& name, const std::string& type_name, const std::string& qos_profile) {
  std::lock_guard<std::mutex> l(m_);
  if (closed_ || closing_) fail(path_, "add_topic('" + name + "') after close");
  auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second.second != type_name)
      fail(path_, "topic '" + name + "' declared with type '" + type_name + "' but already has '" + it->second.second + "'");
    return;
  }
  Stmt s(db_, path_, "INSERT INTO topics(name, type_name, qos_profile) VALUES (?, ?, ?)");
  sqlite3_bind_text(s.get(), 1, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.get(), 2, type_name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(s.get(), 3, qos_profile.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(s.get()) != SQLITE_DONE) fail(path_, "cannot add topic '" + name + "'", db_);
  topics_[name] = {sqlite3_last_insert_rowid(db_), type_name};
}

bool Writer::write(Sample&& s) {
  {
    std::lock_guard<std::mutex> l(m_);
    if (closing_ || closed_ || !error_.empty() || topics_.count(s.topic) == 0 ||
        stats_.queue_bytes + s.payload.size() > opts_.max_queue_bytes) {
      ++stats_.dropped;
      return false;
    }
    stats_.queue_bytes += s.payload.size();
    ++stats_.queued;
    queue_.push_back(std::move(s));
    if (queue_.size() < opts_.batch_size) return true;
  }
  cv_.notify_one();
  return true;
}

void Writer::flush() {
  std::unique_lock<std::mutex> l(m_);
  cv_.notify_one();
  // Bounded by the writer thread's progress; it ends on close() or an error.
  done_cv_.wait(l, [this] { return (queue_.empty() && in_flight_ == 0) || closed_ || !error_.empty(); });
}

void Writer::close() {
  {
    std::lock_guard<std::mutex> l(m_);
    if (closed_) return;
    closing_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> l(m_);
  if (db_) {
    // Fold the WAL back into the main file so the recording is one self-contained file.
    sqlite3_exec(db_, "PRAGMA wal_checkpoint(TRUNCATE);", nullptr, nullptr, nullptr);
    sqlite3_close(db_);
    db_ = nullptr;
  }
  closed_ = true;
  done_cv_.notify_all();
}

WriterStats Writer::stats() const {
  std::lock_guard<std::mutex> l(m_);
  return stats_;
}

std::string Writer::error() const {
  std::lock_guard<std::mutex> l(m_);
  return error_;
}

void Writer::run() {
  const auto period = std::chrono::duration<double>(opts_.flush_period_s);
  std::unique_lock<std::mutex> l(m_);
  for (;;) {
    cv_.wait_for(l, period, [this] { return closing_ || queue_.size() >= opts_.batch_size; });
    if (!queue_.empty() && error_.empty()) {
      std::deque<Sample> batch;
      const size_t n = std::min(queue_.size(), opts_.batch_size);
      for (size_t i = 0; i < n; ++i) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
      in_flight_ = n;
      l.unlock();
      std::string err;
      try {
        commit(batch);
      } catch (const std::exception& e) {
        err = e.what();
      }
      l.lock();
      uint64_t bytes = 0;
      for (const auto& s : batch) bytes += s.payload.size();
      stats_.queue_bytes -= bytes;
      in_flight_ = 0;
      if (err.empty()) {
        stats_.written += n;
        ++stats_.transactions;
      } else {
        error_ = err;
        stats_.dropped += n;
      }
      done_cv_.notify_all();
      continue;  // drain without waiting while more is queued
    }
    if (!error_.empty() && !queue_.empty()) {
      for (const auto& s : queue_) stats_.queue_bytes -= s.payload.size();
      stats_.dropped += queue_.size();
      queue_.clear();
    }
    done_cv_.notify_all();
    if (closing_ && queue_.empty()) return;
  }
}

void Writer::commit(std::deque<Sample>& batch) {
  std::map<std::string, int64_t> ids;
  {
    std::lock_guard<std::mutex> l(m_);
    for (const auto& [name, v] : topics_) ids[name] = v.first;
  }
  exec(db_, path_, "BEGIN");
  try {
    Stmt ins(db_, path_,
             "INSERT INTO samples(topic_id, source, seq, sample_time_ns, publish_time_ns, receive_time_ns, payload)"
             " VALUES (?, ?, ?, ?, ?, ?, ?)");
    for (const auto& s : batch) {
      sqlite3_stmt* st = ins.get();
      sqlite3_bind_int64(st, 1, ids.at(s.topic));
      sqlite3_bind_text(st, 2, s.source.c_str(), -1, SQLITE_STATIC);
      sqlite3_bind_int64(st, 3, static_cast<sqlite3_int64>(s.seq));
      sqlite3_bind_int64(st, 4, s.sample_time_ns);
      sqlite3_bind_int64(st, 5, s.publish_time_ns);
      sqlite3_bind_int64(st, 6, s.receive_time_ns);
      if (s.payload.empty())
        sqlite3_bind_zeroblob(st, 7, 0);  // a NULL data pointer would bind SQL NULL
      else
        sqlite3_bind_blob(st, 7, s.payload.data(), static_cast<int>(s.payload.size()), SQLITE_STATIC);
      if (sqlite3_step(st) != SQLITE_DONE) fail(path_, "cannot insert a sample of '" + s.topic + "'", db_);
      sqlite3_reset(st);
      sqlite3_clear_bindings(st);
    }
    exec(db_, path_, "COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

// ---------------------------------------------------------------------------------- Reader

Reader::Reader(const std::string& path) : path_(path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(path, "recording not found");
  if (!S_ISREG(st.st_mode)) fail(path, "not a regular file");
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    std::string e = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    fail(path, "cannot open recording: " + e);
  }
  try {
    // sqlite3_open does not read the file; the first query tells a non-database apart.
    Stmt s(db_, path, "SELECT value FROM meta WHERE key = 'schema_version'");
    const int rc = sqlite3_step(s.get());
    if (rc != SQLITE_ROW) fail(path, "not a DSAA recording (no schema_version)");
    const int v = std::atoi(s.text(0).c_str());
    if (v < 1 || v > kSchemaVersion)
      fail(path, "unsupported recording schema version " + s.text(0) + " (this build reads 1.." + std::to_string(kSchemaVersion) + ")");
    Stmt t(db_, path, "SELECT count(*) FROM topics");
    if (sqlite3_step(t.get()) != SQLITE_ROW) fail(path, "not a DSAA recording (no topics table)", db_);
  } catch (const RecordingError& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    const std::string w = e.what();
    if (w.find("prepare") != std::string::npos) fail(path, "not a DSAA recording or corrupt database: " + w.substr(w.find(": ") + 2));
    throw;
  }
}

Reader::~Reader() { sqlite3_close(db_); }

std::vector<TopicInfo> Reader::topics() const {
  Stmt s(db_, path_,
         "SELECT t.name, t.type_name, t.qos_profile, (SELECT count(*) FROM samples WHERE topic_id = t.id)"
         " FROM topics t ORDER BY t.name");
  std::vector<TopicInfo> out;
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW)
    out.push_back({s.text(0), s.text(1), s.text(2), static_cast<uint64_t>(sqlite3_column_int64(s.get(), 3))});
  if (rc != SQLITE_DONE) fail(path_, "cannot read topics", db_);
  return out;
}

std::optional<TopicInfo> Reader::topic(const std::string& name) const {
  for (auto& t : topics())
    if (t.name == name) return t;
  return std::nullopt;
}

uint64_t Reader::count(const std::string& topic) const {
  auto t = this->topic(topic);
  return t ? t->count : 0;
}

std::string Reader::meta(const std::string& key) const {
  Stmt s(db_, path_, "SELECT value FROM meta WHERE key = ?");
  sqlite3_bind_text(s.get(), 1, key.c_str(), -1, SQLITE_TRANSIENT);
  return sqlite3_step(s.get()) == SQLITE_ROW ? s.text(0) : "";
}

uint64_t Reader::for_each(const Query& q, const std::function<bool(const Sample&)>& fn) const {
  std::string sql =
      "SELECT t.name, t.type_name, s.source, s.seq, s.sample_time_ns, s.publish_time_ns, s.receive_time_ns, s.payload"
      " FROM samples s JOIN topics t ON t.id = s.topic_id";
  if (!q.topics.empty()) {
    sql += " WHERE t.name IN (";
    for (size_t i = 0; i < q.topics.size(); ++i) sql += i ? ",?" : "?";
    sql += ")";
  }
  switch (q.order) {
    case Query::Order::Publish: sql += " ORDER BY s.publish_time_ns, s.id"; break;
    case Query::Order::Receive: sql += " ORDER BY s.receive_time_ns, s.id"; break;
    case Query::Order::Insertion: sql += " ORDER BY s.id"; break;
  }
  Stmt s(db_, path_, sql);
  int i = 1;
  for (const auto& t : q.topics) sqlite3_bind_text(s.get(), i++, t.c_str(), -1, SQLITE_TRANSIENT);
  uint64_t n = 0;
  Sample smp;
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    sqlite3_stmt* st = s.get();
    smp.topic = s.text(0);
    smp.type_name = s.text(1);
    smp.source = s.text(2);
    smp.seq = static_cast<uint64_t>(sqlite3_column_int64(st, 3));
    smp.sample_time_ns = sqlite3_column_int64(st, 4);
    smp.publish_time_ns = sqlite3_column_int64(st, 5);
    smp.receive_time_ns = sqlite3_column_int64(st, 6);
    const auto* b = static_cast<const uint8_t*>(sqlite3_column_blob(st, 7));
    const int len = sqlite3_column_bytes(st, 7);
    smp.payload.assign(b, b + (b ? len : 0));
    ++n;
    if (!fn(smp)) return n;
  }
  if (rc != SQLITE_DONE) fail(path_, "cannot read samples (corrupt recording?)", db_);
  return n;
}

}  // namespace dsaa::recording
