#include <gtest/gtest.h>

#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "dsaa/runtime/process.hpp"

using namespace dsaa::runtime;
using namespace std::chrono_literals;

TEST(Process, ExitCodeAndLog) {
  const std::string log = ::testing::TempDir() + "/proc_test.log";
  std::remove(log.c_str());
  auto p = ChildProcess::spawn({"/bin/sh", "-c", "echo hello; exit 3"}, log);
  auto rc = p.wait_for(5000ms);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 3);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "hello\n");
}

TEST(Process, NiceIsSetInTheChild) {
  // The child's own niceness (field 19 of /proc/self/stat, read by the child itself) is the
  // requested one plus this process's.
  const std::string log = ::testing::TempDir() + "/proc_nice.log";
  std::remove(log.c_str());
  auto p = ChildProcess::spawn({"/bin/sh", "-c", "cut -d' ' -f19 /proc/self/stat"}, log, {}, 7);
  ASSERT_TRUE(p.wait_for(5000ms).has_value());
  std::ifstream in(log);
  int child_nice = -100;
  in >> child_nice;
  std::ifstream self("/proc/self/stat");
  std::string f;
  for (int i = 0; i < 19; ++i) self >> f;
  EXPECT_EQ(child_nice, std::min(19, std::stoi(f) + 7));
  EXPECT_THROW(ChildProcess::spawn({"/bin/true"}, "", {}, 40), std::runtime_error);
  EXPECT_THROW(ChildProcess::spawn({"/bin/true"}, "", {}, 0, 100), std::runtime_error);
}

TEST(Process, RealtimePriorityIsSetInTheChild) {
  // Field 41 of /proc/<pid>/stat is the scheduling policy (1 = SCHED_FIFO), field 40 the RT
  // priority. Only a process with CAP_SYS_NICE may ask for it; otherwise the child runs normally.
  const std::string log = ::testing::TempDir() + "/proc_rt.log";
  std::remove(log.c_str());
  auto p = ChildProcess::spawn({"/bin/sh", "-c", "cut -d' ' -f40,41 /proc/self/stat"}, log, {}, 0, 5);
  ASSERT_TRUE(p.wait_for(5000ms).has_value());
  std::ifstream in(log);
  int prio = -1, policy = -1;
  in >> prio >> policy;
  if (geteuid() != 0) {
    EXPECT_EQ(policy, 0) << "not root: the normal scheduler";
    GTEST_SKIP() << "not root: SCHED_FIFO not permitted";
  }
  EXPECT_EQ(policy, 1);
  EXPECT_EQ(prio, 5);
}

TEST(Process, CpuAffinityIsSetInTheChild) {
  // The child reads its own allowed CPUs (/proc/self/status); a topology's `cpus` key.
  const std::string log = ::testing::TempDir() + "/proc_cpus.log";
  std::remove(log.c_str());
  auto p = ChildProcess::spawn({"/bin/sh", "-c", "grep Cpus_allowed_list /proc/self/status"}, log, {}, 0, 0, {0});
  ASSERT_TRUE(p.wait_for(5000ms).has_value());
  std::ifstream in(log);
  std::string key, list;
  in >> key >> list;
  EXPECT_EQ(list, "0");
  EXPECT_THROW(ChildProcess::spawn({"/bin/true"}, "", {}, 0, 0, {-1}), std::runtime_error);
  EXPECT_THROW(ChildProcess::spawn({"/bin/true"}, "", {}, 0, 0, {CPU_SETSIZE}), std::runtime_error);
}

TEST(Process, StopTerminatesAndKillsStubbornChildren) {
  auto p = ChildProcess::spawn({"/bin/sleep", "30"});
  EXPECT_TRUE(p.running());
  EXPECT_EQ(p.stop(2000ms), 128 + SIGTERM);
  // A child that ignores SIGTERM is killed after the grace period.
  auto q = ChildProcess::spawn({"/bin/sh", "-c", "trap '' TERM; sleep 30"});
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(q.stop(300ms), 128 + SIGKILL);
}

TEST(Process, NotExecutableIsAClearError) {
  try {
    ChildProcess::spawn({"/nonexistent/binary"});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/binary' is not executable"), std::string::npos);
  }
}

TEST(Process, SampleOwnResources) {
  auto a = sample_process(getpid());
  ASSERT_TRUE(a);
  volatile double x = 0;
  for (int i = 0; i < 20000000; ++i) x = x + i * 1e-9;  // burn some CPU (bounded)
  auto b = sample_process(getpid());
  ASSERT_TRUE(b);
  EXPECT_GT(b->rss_bytes, 100000u);
  EXPECT_GE(b->cpu_seconds, a->cpu_seconds);
  EXPECT_GE(cpu_percent(*a, *b), 0.0);
  EXPECT_FALSE(sample_process(999999999));
}

// A health sample published a few milliseconds after the previous one (a state change) must not
// divide a clock tick by those milliseconds: figures are over windows of at least 0.5 s.
TEST(Process, HealthRatesAreOverWindowsOfAtLeastTheMinimum) {
  HealthRates r(0.5);
  ProcSample p0{10.0, 1, 100.0};
  r.start(100.0, p0);
  // 3 ms later, one 10 ms tick of CPU and 1 count: too soon, the figures stay 0.
  r.update(100.003, ProcSample{10.01, 1, 100.003}, {{"plots", 1}});
  EXPECT_DOUBLE_EQ(r.cpu_percent(), 0.0);
  EXPECT_DOUBLE_EQ(r.rate_hz("plots"), 0.0);
  // 1 s after the start: 0.02 s of CPU (2 %), 11 counts (11 Hz).
  r.update(101.0, ProcSample{10.02, 1, 101.0}, {{"plots", 11}});
  EXPECT_NEAR(r.cpu_percent(), 2.0, 1e-9);
  EXPECT_NEAR(r.rate_hz("plots"), 11.0, 1e-9);
  // 5 ms later again: the last figures are repeated, the baseline stays.
  r.update(101.005, ProcSample{10.03, 1, 101.005}, {{"plots", 12}, {"new", 3}});
  EXPECT_NEAR(r.cpu_percent(), 2.0, 1e-9);
  EXPECT_NEAR(r.rate_hz("plots"), 11.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.rate_hz("new"), 0.0);
  // 0.5 s after the last window: 0.03 s of CPU since it (6 %), 4 plots (8 Hz), 3 new (6 Hz).
  r.update(101.5, ProcSample{10.05, 1, 101.5}, {{"plots", 15}, {"new", 3}});
  EXPECT_NEAR(r.cpu_percent(), 6.0, 1e-9);
  EXPECT_NEAR(r.rate_hz("plots"), 8.0, 1e-9);
  EXPECT_NEAR(r.rate_hz("new"), 6.0, 1e-9);
  // A counter that went back (reset) gives rate 0, never a negative or wrapped-around one.
  r.update(102.5, ProcSample{10.06, 1, 102.5}, {{"plots", 2}});
  EXPECT_DOUBLE_EQ(r.rate_hz("plots"), 0.0);
}
