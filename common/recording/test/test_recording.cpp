#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>

#include "dsaa/recording/recording.hpp"

using namespace dsaa::recording;

namespace {
std::string tmp_path(const std::string& name) {
  return "/tmp/dsaa_test_recording_" + std::to_string(::getpid()) + "_" + name + ".db";
}
Sample make(const std::string& topic, uint64_t seq, int64_t pub_ns, std::vector<uint8_t> payload) {
  Sample s;
  s.topic = topic;
  s.type_name = topic == "a" ? "dsaa::msg::A" : "dsaa::msg::B";
  s.source = "src_" + topic;
  s.seq = seq;
  s.sample_time_ns = static_cast<int64_t>(seq) * 1000;
  s.publish_time_ns = pub_ns;
  s.receive_time_ns = pub_ns + 7;
  s.payload = std::move(payload);
  return s;
}
}  // namespace

TEST(Recording, AnExistingFileIsNeverOverwritten) {
  const auto path = tmp_path("existing");
  const auto seg1 = "/tmp/dsaa_test_recording_" + std::to_string(::getpid()) + "_existing.1.db";
  const auto seg2 = "/tmp/dsaa_test_recording_" + std::to_string(::getpid()) + "_existing.2.db";
  {
    Writer w(path);
    EXPECT_EQ(w.path(), path);
    w.add_topic("a", "dsaa::msg::A", "truth");
    for (uint64_t i = 1; i <= 10; ++i) ASSERT_TRUE(w.write(make("a", i, static_cast<int64_t>(i), {1, 2, 3})));
    w.close();
  }
  // Refused by default, naming the file; the first recording is untouched.
  try {
    Writer again(path);
    FAIL() << "an existing recording was opened for writing";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("never overwritten"), std::string::npos);
  }
  EXPECT_EQ(Reader(path).count("a"), 10u);
  // A new segment beside it when asked (the recorder restarted on the same path), then the next.
  WriterOptions o;
  o.existing = Existing::NewSegment;
  {
    Writer w(path, o);
    EXPECT_EQ(w.path(), seg1);
    w.add_topic("a", "dsaa::msg::A", "truth");
    ASSERT_TRUE(w.write(make("a", 1, 1, {9})));
    w.close();
  }
  {
    Writer w(path, o);
    EXPECT_EQ(w.path(), seg2);
  }
  EXPECT_EQ(Reader(path).count("a"), 10u);
  EXPECT_EQ(Reader(seg1).count("a"), 1u);
  for (const auto& p : {path, seg1, seg2}) {
    std::remove(p.c_str());
    std::remove((p + "-wal").c_str());
    std::remove((p + "-shm").c_str());
  }
}

TEST(Recording, RoundTripKeepsEveryFieldAndCount) {
  const auto path = tmp_path("roundtrip");
  {
    WriterOptions o;
    o.batch_size = 64;  // several transactions
    Writer w(path, o);
    w.add_topic("a", "dsaa::msg::A", "truth");
    w.add_topic("b", "dsaa::msg::B", "sensor_fast");
    for (uint64_t i = 1; i <= 1000; ++i) {
      ASSERT_TRUE(w.write(make("a", i, 2000 + static_cast<int64_t>(i) * 10, {uint8_t(i), uint8_t(i >> 8), 0xAB})));
      if (i % 4 == 0) {
        ASSERT_TRUE(w.write(make("b", i / 4, 2005 + static_cast<int64_t>(i) * 10, {})));
      }
    }
    w.flush();
    EXPECT_EQ(w.stats().written, 1250u);
    EXPECT_EQ(w.stats().dropped, 0u);
    EXPECT_GE(w.stats().transactions, 1250u / 64);
    EXPECT_EQ(w.error(), "");
  }
  Reader r(path);
  EXPECT_EQ(r.meta("schema_version"), "1");
  EXPECT_EQ(r.count("a"), 1000u);
  EXPECT_EQ(r.count("b"), 250u);
  EXPECT_EQ(r.count("absent"), 0u);
  auto ta = r.topic("a");
  ASSERT_TRUE(ta);
  EXPECT_EQ(ta->type_name, "dsaa::msg::A");
  EXPECT_EQ(ta->qos_profile, "truth");

  uint64_t next = 1;
  r.for_each({{"a"}, Query::Order::Insertion}, [&](const Sample& s) {
    EXPECT_EQ(s.topic, "a");
    EXPECT_EQ(s.seq, next);
    EXPECT_EQ(s.source, "src_a");
    EXPECT_EQ(s.sample_time_ns, static_cast<int64_t>(next) * 1000);
    EXPECT_EQ(s.receive_time_ns - s.publish_time_ns, 7);
    EXPECT_EQ(s.payload, (std::vector<uint8_t>{uint8_t(next), uint8_t(next >> 8), 0xAB}));
    ++next;
    return true;
  });
  EXPECT_EQ(next, 1001u);

  // Publish order interleaves a and b: each b (published at +5 ns) comes right after its a.
  int64_t last = 0;
  std::string prev_topic;
  uint64_t n = r.for_each({{}, Query::Order::Publish}, [&](const Sample& s) {
    EXPECT_GE(s.publish_time_ns, last);
    if (s.topic == "b") {
      EXPECT_EQ(prev_topic, "a");
    }
    last = s.publish_time_ns;
    prev_topic = s.topic;
    return true;
  });
  EXPECT_EQ(n, 1250u);
  // Early stop.
  EXPECT_EQ(r.for_each({}, [](const Sample&) { return false; }), 1u);
  std::remove(path.c_str());
}

TEST(Recording, WriterRefusesUnknownTopicAndTypeConflict) {
  const auto path = tmp_path("refuse");
  Writer w(path);
  w.add_topic("a", "dsaa::msg::A", "truth");
  w.add_topic("a", "dsaa::msg::A", "truth");  // idempotent
  EXPECT_THROW(w.add_topic("a", "dsaa::msg::Other", "truth"), RecordingError);
  EXPECT_FALSE(w.write(make("b", 1, 1, {1})));
  EXPECT_EQ(w.stats().dropped, 1u);
  w.close();
  EXPECT_FALSE(w.write(make("a", 1, 1, {1})));
  EXPECT_EQ(w.stats().dropped, 2u);
  std::remove(path.c_str());
}

TEST(Recording, QueueLimitDropsAndCounts) {
  const auto path = tmp_path("limit");
  WriterOptions o;
  o.max_queue_bytes = 100;
  o.batch_size = 1000;
  o.flush_period_s = 10;  // nothing is committed before close: the queue only grows
  Writer w(path, o);
  w.add_topic("a", "dsaa::msg::A", "truth");
  EXPECT_TRUE(w.write(make("a", 1, 1, std::vector<uint8_t>(60, 1))));
  EXPECT_FALSE(w.write(make("a", 2, 2, std::vector<uint8_t>(60, 2))));  // 120 > 100
  EXPECT_TRUE(w.write(make("a", 3, 3, std::vector<uint8_t>(40, 3))));   // exactly 100
  w.close();
  EXPECT_EQ(w.stats().dropped, 1u);
  EXPECT_EQ(w.stats().written, 2u);
  Reader r(path);
  EXPECT_EQ(r.count("a"), 2u);
  std::remove(path.c_str());
}

TEST(Recording, BadWriterPathNamesThePath) {
  try {
    Writer w("/nonexistent_dir_dsaa/x.db");
    FAIL() << "expected RecordingError";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_dsaa/x.db"), std::string::npos) << e.what();
  }
}

TEST(Recording, MissingCorruptAndForeignFilesGiveClearErrors) {
  auto expect_error = [](const std::string& path, const std::string& fragment) {
    try {
      Reader r(path);
      r.topics();
      FAIL() << "expected RecordingError for " << path;
    } catch (const RecordingError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find(path), std::string::npos) << w;
      EXPECT_NE(w.find(fragment), std::string::npos) << w;
    }
  };
  expect_error(tmp_path("missing"), "not found");

  const auto garbage = tmp_path("garbage");
  {
    std::ofstream f(garbage, std::ios::binary);
    for (int i = 0; i < 4096; ++i) f.put(static_cast<char>((i * 37) & 0xff));
  }
  expect_error(garbage, "corrupt");
  std::remove(garbage.c_str());

  const auto foreign = tmp_path("foreign");
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE other(x INTEGER); INSERT INTO other VALUES (1);", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  expect_error(foreign, "not a DSAA recording");
  std::remove(foreign.c_str());

  // A recording whose header pages are overwritten (truncated/damaged file).
  const auto damaged = tmp_path("damaged");
  {
    Writer w(damaged);
    w.add_topic("a", "dsaa::msg::A", "truth");
    for (uint64_t i = 1; i <= 50; ++i) w.write(make("a", i, static_cast<int64_t>(i), std::vector<uint8_t>(100, 5)));
    w.close();
  }
  {
    std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(0);
    for (int i = 0; i < 200; ++i) f.put('X');
  }
  expect_error(damaged, "corrupt");
  std::remove(damaged.c_str());
}
